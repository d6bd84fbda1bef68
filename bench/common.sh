# Shared by the bench scripts (sourced): the scenes of issue 2, a clock, the check that the
# binaries exist, and a scratch folder that is removed on exit and becomes the working folder.
bench_scenes=(sphere_640x480 sphere_1920x1080 spheres_20x20)

now() { date +%s.%N; }

require_executables() {  # require_executables PATH...: exits 1 naming the first missing one
  for b in "$@"; do
    [ -x "$b" ] || { echo "bench: $b is missing (build it first)" >&2; exit 1; }
  done
}

enter_scratch() {  # a fresh folder, removed on exit, as the working folder
  bench_work="$(mktemp -d)"
  trap 'rm -rf "$bench_work"' EXIT
  cd "$bench_work"
}
