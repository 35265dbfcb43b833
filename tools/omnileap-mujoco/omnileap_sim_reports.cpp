// omnileap-sim's per-jump table and JSON (jump_report.cpp) and its 1 kHz
// CSV log (tick_log.cpp) and its sweep summary (sweep_summary.cpp), compiled into this tool from their one source, so
// both engines print the same columns and write the same JSON keys and CSV
// columns (a tool cannot link another tool's objects; these files are not a
// module because they allocate and do file I/O, which hil/ may not).
#include "tools/omnileap-sim/jump_report.cpp"
#include "tools/omnileap-sim/tick_log.cpp"
#include "tools/omnileap-sim/sweep_summary.cpp"
