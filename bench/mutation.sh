#!/usr/bin/env bash
# Mutation testing of one package against its own quick tests (docs/mutation.md).
#
#   bash bench/mutation.sh stats|transforms|sims [mutant pattern]
#
# mutmut (configured in pyproject.toml) runs in a temporary copy of the committed tree,
# mutating src/nongauss/<package> and running, for each mutant, the tests of that
# package that reach the mutated function (tests/<package>, and for transforms the
# public defaults). It prints each surviving mutant, the counts and the score
# (killed / all). MUTMUT_CHILDREN sets the parallel children (default: the cores);
# MUTMUT_KEEP=folder keeps the run (its mutants and results) in that folder.
# Not in CI: a package takes hours.
set -euo pipefail
package=${1:?usage: bash bench/mutation.sh stats|transforms|sims [mutant pattern]}
pattern=${2:-nongauss.$package.*}
case $package in
    stats) tests='"tests/stats"' ;;
    transforms) tests='"tests/transforms", "tests/test_public_defaults.py", "tests/test_masks.py"' ;;
    sims) tests='"tests/sims"' ;;
    *) echo "bench/mutation.sh: unknown package '$package': expected stats, transforms or sims" >&2; exit 2 ;;
esac
command -v mutmut >/dev/null || { echo "bench/mutation.sh: pip install mutmut first" >&2; exit 2; }
repo=$(git rev-parse --show-toplevel)
work=${MUTMUT_KEEP:-$(mktemp -d)}
mkdir -p "$work"
# MUTMUT_KEEP=folder keeps the run there, for `cd folder && mutmut show <mutant>`
[ -n "${MUTMUT_KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
git -C "$repo" archive HEAD | tar -x -C "$work"
cd "$work"
sed -i \
    -e "s|^only_mutate = .*|only_mutate = [\"src/nongauss/$package/*\"]|" \
    -e "s|^pytest_add_cli_args_test_selection = .*|pytest_add_cli_args_test_selection = [$tests]|" \
    pyproject.toml
# CAMB's spectrum once for the whole run, not once per mutant; failing property tests
# unshrunk (tests/conftest.py); one BLAS thread per child, as the workflow's jobs.
export NONGAUSS_TEST_SPECTRUM_CACHE="$work/.spectrum-cache"
export NONGAUSS_HYPOTHESIS_PROFILE=mutation
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
start=$(date +%s)
mutmut run --max-children "${MUTMUT_CHILDREN:-$(nproc)}" "$pattern" > mutmut.log 2>&1 || {
    tail -40 mutmut.log >&2
    exit 1
}
seconds=$(( $(date +%s) - start ))
mutmut results --all true > results.txt
grep -v ": killed$" results.txt || true
python - "$package" "$pattern" "$seconds" <<'PY'
import collections, sys
package, pattern, seconds = sys.argv[1:]
counts = collections.Counter(line.rsplit(": ", 1)[1].strip() for line in open("results.txt") if ": " in line)
counts.pop("not checked", None)  # outside the pattern
total = sum(counts.values())
killed = counts["killed"]
print(f"{package} ({pattern}): {total} mutants, " + ", ".join(f"{k} {v}" for k, v in counts.most_common()))
print(f"score {killed}/{total} = {100 * killed / max(total, 1):.1f} % killed, in {seconds} s")
PY
