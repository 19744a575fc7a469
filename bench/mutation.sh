#!/usr/bin/env bash
# Mutation testing of one package against its own quick tests (docs/mutation.md).
#
#   bash bench/mutation.sh stats|transforms|sims|masks|sky|analysis|tables|paper [pattern ...]
#
# mutmut (configured in pyproject.toml) runs in a temporary copy of the committed tree,
# mutating src/nongauss/<package> (or the module <package>.py) and running, for each mutant, the tests of that
# package that reach the mutated function (tests/<package>, and for transforms the
# public defaults). It prints each surviving mutant, the counts and the score
# (killed / all). MUTMUT_CHILDREN sets the parallel children (default: the cores);
# MUTMUT_KEEP=folder keeps the run (its mutants and results) in that folder.
# Not in CI: a package takes hours.
set -euo pipefail
usage="bash bench/mutation.sh stats|transforms|sims|masks|sky|analysis|tables|paper [mutant pattern ...]"
package=${1:?usage: $usage}
# the mutants run: those of the patterns given (e.g. one module's, or a few functions'),
# else the whole package's
patterns=("${@:2}")
[ ${#patterns[@]} -gt 0 ] || patterns=("nongauss.$package.*")
pattern="${patterns[*]}"
# what is mutated (a package's folder, or one module) and the quick tests run against it
source_glob="src/nongauss/$package/*"
case $package in
    stats) tests='"tests/stats"' ;;
    transforms) tests='"tests/transforms", "tests/test_public_defaults.py", "tests/test_masks.py"' ;;
    sims) tests='"tests/sims"' ;;
    masks) source_glob=src/nongauss/masks.py
        tests='"tests/test_masks.py", "tests/transforms/test_mask_reach.py", "tests/transforms/test_user_map_path.py"' ;;
    sky) source_glob=src/nongauss/sky.py; tests='"tests/test_sky.py", "tests/test_sky_patches.py"' ;;
    analysis) source_glob=src/nongauss/analysis.py
        tests='"tests/transforms/test_analysis.py", "tests/transforms/test_user_map_path.py", "tests/test_workers.py", "tests/test_null.py", "tests/test_analysis_paths.py"' ;;
    tables) source_glob=src/nongauss/tables.py
        tests='"tests/test_tables.py", "tests/test_error_columns.py", "tests/stats/test_golden_summary.py"' ;;
    paper) source_glob=src/nongauss/paper.py
        tests='"tests/test_tables.py", "tests/test_error_columns.py", "tests/stats/test_golden_summary.py"' ;;
    *) echo "bench/mutation.sh: unknown package '$package': expected one of $usage" >&2; exit 2 ;;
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
    -e "s|^only_mutate = .*|only_mutate = [\"$source_glob\"]|" \
    -e "s|^pytest_add_cli_args_test_selection = .*|pytest_add_cli_args_test_selection = [$tests]|" \
    pyproject.toml
# CAMB's spectrum once for the whole run, not once per mutant; failing property tests
# unshrunk (tests/conftest.py); one BLAS thread per child, as the workflow's jobs.
export NONGAUSS_TEST_SPECTRUM_CACHE="$work/.spectrum-cache"
# and the command line's and workflow's cache there too: a mutant never writes into the
# user's ~/.cache (a mutated CAMB setting would be kept under the true key)
export NONGAUSS_CACHE="$work/.cache"
export NONGAUSS_HYPOTHESIS_PROFILE=mutation
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
start=$(date +%s)
mutmut run --max-children "${MUTMUT_CHILDREN:-$(nproc)}" "${patterns[@]}" > mutmut.log 2>&1 || {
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
