# omnileap-fw: `make STATIC=1 build/bin/omnileap-fw` links a stripped, fully
# static binary (for a robot computer without the build's shared libraries).
# FORCE relinks so switching STATIC on and off always gives the asked-for kind.
ifeq ($(STATIC),1)
TOOL_LDLIBS_omnileap-fw := -static -s
$(BIN)/omnileap-fw: FORCE
endif
