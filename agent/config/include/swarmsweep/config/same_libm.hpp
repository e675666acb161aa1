// Same seed, same result on every x86-64 CPU: glibc's libm chooses its sin, cos, exp, pow, atan2
// and log by CPU when a process starts, and its FMA variants differ from the others in the last
// bit for about 1 input in 1,400 (glibc 2.36, measured over 5 million inputs each). That changed a
// paper run's result (RB seed 23's min_separation_m). Every x86-64 CPU runs the other variants.
#pragma once

namespace swarmsweep::config {

// Call first thing in main. Re-executes this process once (same pid, same arguments) with
// GLIBC_TUNABLES telling glibc not to use FMA (appended to a glibc.cpu.hwcaps of the user's), so
// that a companion computer without FMA computes what this one does. It does nothing where libm
// has no such choice (not x86-64 glibc), under valgrind (the new image would run outside it), or
// setuid or with file capabilities (glibc then ignores the tunable).
// Started through the dynamic loader, or if the re-execution fails, it warns and goes on.
void use_the_libm_every_cpu_has(char** argv);

}  // namespace swarmsweep::config
