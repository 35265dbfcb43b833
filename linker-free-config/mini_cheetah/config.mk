# Build flags of the mini_cheetah configuration: target CPU. The robot's
# computer is an Intel NUC class x86-64; builds on the robot use -march=native.
MARCH := -march=native
