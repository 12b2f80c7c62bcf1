// VOLVIS_FORCE_INLINE: a function inlined into every caller, for the packet loops, whose
// helpers must keep their vectors in registers (an out-of-line call spills them).
//
// The sanitizer build leaves inlining to the compiler: forced, clang at -O1 spends most
// of that build's time on the integrators' inlined loop bodies, and its tests need the
// instrumentation, not the speed.
#pragma once

#if defined(VOLVIS_SANITIZE)
#define VOLVIS_FORCE_INLINE
#else
#define VOLVIS_FORCE_INLINE __attribute__((always_inline))
#endif
