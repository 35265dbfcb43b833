# The C-interface example links the controller only through libomnileap.a.
TOOL_LDLIBS_capi-example := $(OMNILEAP_LIB)
$(BIN)/capi-example: $(OMNILEAP_LIB)
