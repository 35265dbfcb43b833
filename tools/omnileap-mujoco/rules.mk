# omnileap-mujoco and its unit tests link Debian's libmujoco-dev (2.2.2,
# tools/install-deps.sh); the Makefile's PROGRAM_RULES add LDLIBS_<dir>.
LDLIBS_tools/omnileap-mujoco := -lmujoco
LDLIBS_tests/unit/mujoco := -lmujoco
