#!/bin/sh
# Fails when a gentrack library references an allocator or stdio symbol, or
# (with --no-double) a double-precision soft-float helper: the library is
# float32 throughout, for single-precision MCU FPUs.
# usage: check_symbols.sh [--no-double] NM LIBRARY
set -eu
no_double=0
if [ "${1:-}" = "--no-double" ]; then no_double=1; shift; fi
nm_tool=$1
lib=$2
forbidden='malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|sbrk|_sbrk|printf|fprintf|sprintf|snprintf|vprintf|vfprintf|vsnprintf|puts|fputs|putchar|fputc|fwrite|fread|fopen|fclose|fflush|fseek|ftell|getc|fgetc|fgets|scanf|fscanf|sscanf|perror|abort|exit|_exit|atexit|assert|__assert_fail|__assert_func|__assert|stdout|stderr|stdin|_impure_ptr|__errno_location|__errno|errno|setjmp|longjmp|signal|raise|time|clock'
if [ "$no_double" -eq 1 ]; then
    forbidden="$forbidden|__aeabi_d[a-z0-9]*|__aeabi_[fiul]*2d|__aeabi_ui2d|__aeabi_l2d|__aeabi_ul2d|floor|ceil|sqrt|exp|log|pow|fabs|round|trunc|fmod|nextafter|hypot"
fi
tmp=${TMPDIR:-/tmp}/gentrack-sym.$$
trap 'rm -f "$tmp".u "$tmp".d' EXIT
# Symbols the library needs from outside: undefined somewhere, defined nowhere
# in it (an archive's members refer to each other). Versions (@GLIBC_..) cut.
"$nm_tool" -u "$lib" 2>/dev/null | awk 'NF && $NF !~ /:$/ {print $NF}' | sed 's/@.*//' | sort -u > "$tmp".u
"$nm_tool" --defined-only "$lib" 2>/dev/null | awk 'NF >= 3 {print $3}' | sed 's/@.*//' | sort -u > "$tmp".d
undef=$(comm -23 "$tmp".u "$tmp".d)
bad=$(printf '%s\n' "$undef" | grep -Ex "($forbidden)" || true)
if [ -n "$bad" ]; then
  echo "FAIL: $lib references forbidden symbols:"
  printf '  %s\n' $bad
  exit 1
fi
n=$(printf '%s\n' "$undef" | grep -c . || true)
echo "OK: $lib needs $n outside symbols, none from the heap or stdio:" $undef
