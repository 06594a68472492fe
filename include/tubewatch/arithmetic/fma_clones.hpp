#pragma once
// TUBEWATCH_FMA_CLONES: a function compiled twice, for CPUs with and without the
// FMA instruction, chosen at load time (GCC function multi-versioning). Why: the
// directed roundings (rounding.hpp) decide the side of each product's error with
// std::fma, which without -mfma is a call into libm through the PLT; in a clone
// for FMA CPUs it is one instruction, and the header functions inlined into the
// clone get it too. Both clones give the same doubles (fma is correctly rounded
// either way): the closed-loop regression suite compares them bit for bit with
// the reference (TUBEWATCH_TICK_ROUNDING paths) on every run. Worth it on a hot
// function that does much interval arithmetic per call (the ifunc dispatch costs
// an indirect call). Every call in such a function is inlined (flatten): an
// Interval operator left out of line (GCC stops inlining operator* once its
// branchless roundings make it long) is compiled once, for the default target,
// and its std::fma is then the libm call again (lag_axis_advance: 16 % of the
// drone model's online update went to it). Functions marked noinline (the
// rare slow paths of branchless_rounding.hpp) stay calls. GCC on x86-64 only;
// elsewhere one build.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define TUBEWATCH_FMA_CLONES [[gnu::target_clones("fma", "default"), gnu::flatten]]
#else
#define TUBEWATCH_FMA_CLONES
#endif
