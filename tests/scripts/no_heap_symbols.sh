#!/usr/bin/env bash
# Link-level proof of the no-heap, no-exception rule: no library built from
# control/, drivers/, hil/, firmware/ or platform/ references an allocator,
# operator new/delete or the exception runtime. (The run-time proof is the
# counting-allocator test in tests/unit/alloc.)
set -u
shopt -s nullglob
libs=(build/obj/*/*/*/lib/lib{control,drivers,hil,firmware,platform}_*.a build/lib/libomnileap.a build/test/*/lib/libomnileap.a)
[ ${#libs[@]} -gt 0 ] || { echo "no libraries built"; exit 1; }
pattern=' U (malloc|calloc|realloc|free|posix_memalign|aligned_alloc|memalign|_Znwm|_Znam|_ZnwmSt11align_val_t|_ZnamSt11align_val_t|_ZdlPv|_ZdaPv|_ZdlPvm|_ZdlPvSt11align_val_t|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__gxx_personality_v0)$'
bad=0
for lib in "${libs[@]}"; do
  hits=$(nm -u "$lib" 2>/dev/null | grep -E "$pattern" | sort -u)
  if [ -n "$hits" ]; then
    echo "$lib references:"; echo "$hits" | sed 's/^/    /'; bad=1
  fi
done
echo "checked ${#libs[@]} libraries"
exit $bad
