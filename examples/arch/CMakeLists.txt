# The ARCH-COMP problems of docs/integration.md as programs a user can copy: the
# field in a few lines, the initial set, the property checked. Built with the
# tree and run by ctest (label `examples`): exit 0 when the property is proved.
foreach(name laub_loomis van_der_pol coupled_van_der_pol lotka_volterra robertson)
  add_executable(arch_${name} ${name}.cpp)
  target_link_libraries(arch_${name} PRIVATE tubewatch tubewatch_flags)
endforeach()
if(TUBEWATCH_BUILD_TESTS)
  foreach(w 0.01 0.05 0.1)
    add_test(NAME example_arch_laub_loomis_W${w} COMMAND arch_laub_loomis ${w})
  endforeach()
  add_test(NAME example_arch_van_der_pol COMMAND arch_van_der_pol)
  add_test(NAME example_arch_lotka_volterra COMMAND arch_lotka_volterra)
  add_test(NAME example_arch_robertson_1 COMMAND arch_robertson 1)
  set_tests_properties(example_arch_laub_loomis_W0.01 example_arch_laub_loomis_W0.05 example_arch_laub_loomis_W0.1
                       example_arch_van_der_pol example_arch_lotka_volterra example_arch_robertson_1
                       PROPERTIES LABELS examples)
  # CVDP23 takes minutes (a few thousand pieces): the long label, off the suite.
  add_test(NAME example_arch_coupled_van_der_pol COMMAND arch_coupled_van_der_pol)
  set_tests_properties(example_arch_coupled_van_der_pol PROPERTIES LABELS "long;examples")
endif()
