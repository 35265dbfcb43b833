# The robot computer of this configuration: its name and the compiler's CPU
# flags for it. They apply to the robot binary only (`make robot` ->
# build/robot/<config>/<ROBOT_CPU>/omnileap-fw); tests, tools and benchmarks
# on the build machine use the fixed HOST_MARCH baseline (see the Makefile).
# Never -march=native: the robot binary is usually built on another machine.
#
# The paper's computer: an Intel NUC with an i3-8145U (Whiskey Lake, the
# Skylake core: AVX2 and FMA, no AVX-512).
ROBOT_CPU := nuc-i3-8145u
ROBOT_MARCH := -march=skylake
# Other robot computers, for a copy of this file:
#   the Mini Cheetah's UP board (Atom x5-z8350, Airmont: SSE4.2, no AVX)
#     ROBOT_CPU := up-board-x5-z8350
#     ROBOT_MARCH := -march=silvermont
#   any CPU with AVX2 and FMA (Haswell, Zen and later)
#     ROBOT_CPU := x86-64-v3
#     ROBOT_MARCH := -march=x86-64-v3
