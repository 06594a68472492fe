// The target that compiles the tests' precompiled header once (tests/CMakeLists.txt,
// tubewatch_test_pch); every test program reuses it. No code of its own (its
// main is GoogleTest's, with no test).
