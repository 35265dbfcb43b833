# The C-interface example links the controller only through libomnileap.a
# (its LIBS file names "libomnileap": the library of the same build mode).
