# Shared by the gentrack-demo shell tests (sourced, with $bin set to the
# build's tools folder): a temporary folder removed on exit, pass/fail
# counters, and demo ARGS..., which runs gentrack-demo with its output in
# $tmp/log and its exit status in $tmp/rc.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok: $1"; }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }
demo() { "$bin/gentrack-demo" "$@" >"$tmp/log" 2>&1; echo $? >"$tmp/rc"; }
rc() { cat "$tmp/rc"; }
says() { grep -q -- "$1" "$tmp/log"; }
no_results() { [ ! -e "$1" ] && [ ! -e "$1.partial" ]; }
