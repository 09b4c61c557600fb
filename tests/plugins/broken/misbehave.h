/* Misbehaviours of the broken test drivers that take a process down (isolated mode contains
 * them), chosen by a -DDEFECT_* definition: DEFECT_CRASH (SIGSEGV), DEFECT_ABORT, DEFECT_EXIT
 * (exit(3)) and DEFECT_HANG at MISBEHAVE(), which the drivers call in capture (camera) and fk
 * (arm); DEFECT_CRASH_ON_LOAD crashes while the driver is loaded. */
#ifndef GRASP_TEST_MISBEHAVE_H
#define GRASP_TEST_MISBEHAVE_H

#if defined(DEFECT_CRASH) || defined(DEFECT_ABORT) || defined(DEFECT_EXIT) || defined(DEFECT_HANG)
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>
static void misbehave(void) {
#if defined(DEFECT_CRASH)
  raise(SIGSEGV);
#elif defined(DEFECT_ABORT)
  abort();
#elif defined(DEFECT_EXIT)
  exit(3);
#else
  for (;;) pause();
#endif
}
#define MISBEHAVE() misbehave()
#else
#define MISBEHAVE() ((void)0)
#endif

#if defined(DEFECT_CRASH_ON_LOAD)
#include <signal.h>
__attribute__((constructor)) static void crash_on_load(void) { raise(SIGSEGV); }
#endif

#endif
