#!/usr/bin/env bash
# Mutation check (issue 10): small mutations of the production code that the test suite must
# notice (1-15 from an outside audit, where all but 4 survived every test; 16-17 more of the same
# kind; 18-21 the layer stack's mix, LERC's conservative levels and the vertical datum's sign; 22-23 the
# --max-error knob's refinement and LOD). Applies them one at a time to a scratch copy of the tree (the checkout's tracked and
# untracked, not ignored, files; the checkout itself is never touched), rebuilds only the targets
# the relevant tests need, runs those tests and expects at least one to FAIL (KILLED). A mutation
# whose pattern no longer matches is reported as PATTERN NOT FOUND and fails the script, like a
# survivor: when code moves, update its sed expression here. The unmutated tree must pass the
# selected tests first. Not part of CI: about 15 minutes for all of them on 2 cores.
#
# Usage: scripts/mutants.sh [ID ...]        no IDs: all of them; e.g. scripts/mutants.sh 3 7
# Env:   TC_STORE_DIR    the test stores (tests/make_test_stores.sh); default: the checkout's
#                        build/test-stores if it holds them, else built once in the scratch build
#        TC_MUTANTS_DIR  scratch directory, kept between runs so builds stay incremental
#                        (default: ${TMPDIR:-/tmp}/tc-mutants-$USER)
#        TC_MUTANTS_REV  test a commit's tree instead of the checkout as it is (e.g. HEAD~3)
#        JOBS            build jobs (default 2)
# Exit status: 0 when every selected mutation was killed; 1 otherwise.
set -uo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scratch=${TC_MUTANTS_DIR:-${TMPDIR:-/tmp}/tc-mutants-$(id -un)}
src=$scratch/src
build=$scratch/build
jobs=${JOBS:-2}

# mutant ID FILE SED TARGETS TESTS DESCRIPTION: one targeted sed expression per mutation; TARGETS
# are built, TESTS is a ctest -R regular expression.
ids=() files=() seds=() targets=() tests=() descs=()
mutant() {
  ids+=("$1") files+=("$2") seds+=("$3") targets+=("$4") tests+=("$5") descs+=("$6")
}
mutant 1 shaders/refine.glsl 's|tr = tp + fp / (fp - fk) \* (tk - tp);|tr = te;|' \
  "test_refine" '^test_refine$' "bicubic refinement returns the unrefined box hit t"
mutant 2 shaders/shade.glsl 's|(1.0 - u_ambient) \* lambert)|(1.0 - u_ambient) * lambert) * 0.993|' \
  "test_golden" '^test_golden$' "hillshade darkened uniformly by 0.7 %"
mutant 3 geo/Camera.cpp 's|std::tan(0.5 \* fovYDeg \* kDegToRad)|std::tan(0.9 * 0.5 * fovYDeg * kDegToRad)|' \
  "test_frames test_gpu_reference" '^test_frames$|^test_gpu_reference$' "Camera::tanHalfFovY of 0.9 x the field of view"
mutant 4 shaders/raycast.comp 's|vec4(float(h.level), float(h.steps), 1.0|vec4(float(h.level + 1), float(h.steps), 1.0|' \
  "test_gpu_reference" '^test_gpu_reference$' "the GPU writes level + 1 to the info image"
mutant 5 app/reference/CpuRayCaster.cpp 's|kappa{std::floor(pGrid.x), std::floor(pGrid.y), pGrid.z}|kappa{pGrid.x, pGrid.y, pGrid.z}|' \
  "test_cpu_lod test_gpu_reference" '^test_cpu_lod$|^test_gpu_reference$' "reference lodOptimal: kappa not floored"
mutant 6 shaders/lod.glsl 's|return 0.25 \* max(cross2(pp, q), max(cross2(pp, r), cross2(q, r)));|return 0.25 * cross2(pp, q);|' \
  "test_gpu_reference" '^test_gpu_reference$' "GPU LOD area of the top face only (no side faces)"
mutant 7 geo/Flight.cpp 's|const Keyframe& a = \*(it - 1);|const Keyframe\& a = keys_.front();|' \
  "test_flight terracast" '^test_flight$' "Flight::at interpolates from the first key"
mutant 8 layers/Colormap.cpp 's|return r.second - std::min(z, 0.0) / zlo \* (r.second - r.first);|return r.first + std::min(z, 0.0) / zlo * (r.second - r.first);|' \
  "test_colormap" '^test_colormap$' "Colormap::fitted below sea level: depths reversed"
mutant 9 clipmap/ClipmapCache.cpp 's|step < 4 \* (m.tileW + m.tileH)|step < 1|' \
  "test_clipmap_cache" '^test_clipmap_cache$' "ClipmapCache::coarseCast looks at the entry cell only"
mutant 10 geo/Goto.cpp 's|rangeM \* f\.|0.5 * rangeM * f.|g' \
  "test_goto" '^test_goto$' "geo::lookAtPose at half the range"
mutant 11 app/viewer/Script.cpp 's|c.m.gotoText(where, range, cmd == "flyto");|c.m.gotoText(where, 2000, cmd == "flyto");|' \
  "test_viewer terracast" '^test_viewer$' "viewer script 'goto P @ RANGE' ignores RANGE"
mutant 12 app/render/OptionTable.cpp 's|o.shade = v == "on";|o.shade = true;|' \
  "test_render_options terracast" '^test_render_options$' "render ignores --shade off"
mutant 13 app/render/OptionTable.cpp 's/o\.sun\(Azimuth\|Elevation\)Deg = p\.\(first\|second\);/(void)p;/' \
  "test_render_options terracast" '^test_render_options$' "render ignores --sun AZ,EL"
mutant 14 app/cli/RenderCommand.cpp 's|a.number("--range", 2000)|2000.0|' \
  "test_render_options terracast" '^test_render_options$' "render --goto ignores --range"
mutant 15 clipmap/ClipmapCache.cpp 's|return slotOwner_\[size_t(plan_.levels\[size_t(l)\].slot(tx, ty))\] == TileKey{l, tx, ty};|return true;|' \
  "test_streaming" '^test_streaming$' "tile map claims tiles that are not resident"
mutant 16 shaders/lod.glsl '0,/vec3 k = vec3(floor(p.xy), p.z);/s//vec3 k = p;/' \
  "test_golden" '^test_golden$' "GPU lodOptimal (l_opt view): kappa not floored"
mutant 17 shaders/tiles.glsl 's|return int(texelFetch(u_tileMap, a / u_heightLayer.tile, 0).r);|return 0;|' \
  "test_streaming" '^test_streaming$' "shader ignores the tile map (l_low = 0 everywhere)"
mutant 18 shaders/colorlayer.glsl 's|base = mix(base, c.rgb, clamp(w \* c.a, 0.0, 1.0));|base = mix(base, c.rgb, clamp(c.a, 0.0, 1.0));|' \
  "test_layer_stack terracast" '^test_layer_stack$' "a colour layer's opacity ignored"
mutant 19 shaders/colorlayer.glsl 's|base = mix(base, c.rgb, clamp(w \* c.a, 0.0, 1.0));|base = pow(mix(sqrt(base), sqrt(c.rgb), clamp(w * c.a, 0.0, 1.0)), vec3(2.0));|' \
  "test_layer_stack terracast" '^test_layer_stack$' "the layer stack mixes gamma-encoded colour (an opaque layer unchanged), not linear light"
mutant 20 clipmap/PyramidBuilder.cpp 's|const double lift = l == 0 ? 0.0 : e \* (1.0 + 0.25 \* attempt) + 1e-4 \* attempt;|const double lift = 0.0;|' \
  "test_codec" '^test_codec$' "lossy LERC parents not lifted: a coarser level may dip below its children"
mutant 21 app/render/StoreStack.cpp 's|const double sign = d == geo::HeightDatum::Ellipsoid ? -1.0 : 1.0;|const double sign = 1.0;|' \
  "test_vertical_datum" '^test_vertical_datum$' "ellipsoidal heights moved up by N instead of down"
mutant 22 shaders/lod.glsl 's|method = cellArea > u_refineArea ? TC_REFINE_LINEAR : TC_REFINE_NONE;|method = TC_REFINE_LINEAR;|' \
  "test_accuracy" '^test_accuracy$' "--refine auto refines every hit, whatever --max-error says"
mutant 23 app/render/RenderOptions.cpp 's|? o.lodBias + std::log2(o.maxErrorPx) : o.lodBias|? o.lodBias : o.lodBias|' \
  "test_accuracy" '^test_accuracy$' "--lod auto ignores --max-error (the pixel rule at 1 px always)"
mutant 24 app/render/RayCasterParams.cpp 's|float(1.05 \* std::sqrt(F \* s|float(0.5 * std::sqrt(F * s|' \
  "test_accuracy" '^test_accuracy$' "--lod-test depth's distances halved: no longer a bound (coarser than the faces test)"
mutant 25 app/bench/RefineQuality.cpp 's|j = 2 \* r - 1; j <= 2 \* r + 2|j = 2 * r; j <= 2 * r + 1|' \
  "test_dense_reference" '^test_dense_reference$' "the dense reference's bounds without the ring of samples the bilinear reads"

selected=("$@")
wanted() {
  [ ${#selected[@]} -eq 0 ] && return 0
  local s
  for s in "${selected[@]}"; do [ "$s" = "$1" ] && return 0; done
  return 1
}
for s in "${selected[@]}"; do
  found=0
  for id in "${ids[@]}"; do [ "$id" = "$s" ] && found=1; done
  [ $found -eq 1 ] || { echo "no mutation $s (there are ${ids[*]})" >&2; exit 2; }
done

log=$scratch/log
mkdir -p "$src" "$build" "$log"
echo "scratch: $scratch (logs in $log)"

# The tree: the checkout's tracked and untracked (not ignored) files as they are, or with
# TC_MUTANTS_REV=REV a commit's (e.g. to see what survives an older test suite). Copied into the
# scratch tree where the content differs, with a fresh mtime, so make rebuilds whatever a previous
# run left mutated; data/ is a link to the checkout's.
tree=$repo
if [ -n "${TC_MUTANTS_REV:-}" ]; then
  tree=$scratch/rev
  rm -rf "$tree" && mkdir -p "$tree"
  git -C "$repo" archive "$TC_MUTANTS_REV" | tar -x -C "$tree" || { echo "no revision $TC_MUTANTS_REV" >&2; exit 2; }
  list() { (cd "$tree" && find . -type f -printf '%P\0'); }
else
  list() { git -C "$repo" ls-files -z --cached --others --exclude-standard; }
fi
list | while IFS= read -r -d '' f; do
  [ -f "$tree/$f" ] || continue
  if ! cmp -s "$tree/$f" "$src/$f"; then
    mkdir -p "$(dirname "$src/$f")"
    cp "$tree/$f" "$src/$f"
  fi
done
ln -sfn "$(readlink -f "$repo/data")" "$src/data"

cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTC_WERROR=OFF > "$log/cmake.txt" 2>&1 ||
  { echo "cmake failed: $log/cmake.txt" >&2; exit 1; }

if [ -z "${TC_STORE_DIR:-}" ]; then
  if [ -f "$repo/build/test-stores/etopo5.tcs/manifest.txt" ]; then
    export TC_STORE_DIR=$repo/build/test-stores
  else
    cmake --build "$build" -j"$jobs" --target terracast > "$log/stores-build.txt" 2>&1 &&
      ctest --test-dir "$build" -R '^stores_fixture$' > "$log/stores.txt" 2>&1 ||
      { echo "could not build the test stores: $log/stores.txt" >&2; exit 1; }
    export TC_STORE_DIR=$build/test-stores
  fi
fi
export TC_DATA_DIR=$src/data
echo "stores: $TC_STORE_DIR"

run_tests() {  # TARGETS REGEX LOGNAME -> 0 pass, 1 a test failed, 2 the build failed
  # shellcheck disable=SC2086
  cmake --build "$build" -j"$jobs" --target $1 > "$log/$3.build.txt" 2>&1 || return 2
  # -FA: never run the stores fixture here (a mutated terracast would rebuild the stores).
  ctest --test-dir "$build" -R "$2" -FA '.*' --output-on-failure > "$log/$3.test.txt" 2>&1 || return 1
  grep -q 'tests passed' "$log/$3.test.txt" || return 3  # no test matched: nothing was checked
  return 0
}

# The unmutated tree must pass the selected mutations' tests, or a "kill" means nothing.
all_targets=() all_tests=()
for i in "${!ids[@]}"; do
  wanted "${ids[$i]}" || continue
  all_targets+=(${targets[$i]})
  all_tests+=("${tests[$i]}")
done
base_regex=$(IFS='|'; echo "${all_tests[*]}")
base_targets=$(printf '%s\n' "${all_targets[@]}" | sort -u | tr '\n' ' ')
echo "baseline: building $base_targets and running the tests unmutated"
run_tests "$base_targets" "$base_regex" baseline
rc=$?
if [ $rc -ne 0 ]; then
  echo "the unmutated tree does not pass (rc $rc): see $log/baseline.*.txt" >&2
  exit 1
fi

results=() bad=0
for i in "${!ids[@]}"; do
  id=${ids[$i]}
  wanted "$id" || continue
  f=${files[$i]}
  start=$(date +%s)
  sed -e "${seds[$i]}" "$tree/$f" > "$src/$f.mutant"
  if cmp -s "$tree/$f" "$src/$f.mutant"; then
    status="PATTERN NOT FOUND"
    rm -f "$src/$f.mutant"
  else
    mv "$src/$f.mutant" "$src/$f"
    run_tests "${targets[$i]}" "${tests[$i]}" "mutant$id"
    case $? in
      0) status=SURVIVED ;;
      1) status=KILLED ;;
      2) status="BUILD FAILED" ;;
      *) status="NO TESTS RAN" ;;
    esac
    cp "$tree/$f" "$src/$f"  # restored, with a fresh mtime: the next build recompiles it
  fi
  [ "$status" = KILLED ] || bad=$((bad + 1))
  results+=("$(printf '%-3s %-62s %-32s %-40s %-17s %4ss' "$id" "${descs[$i]}" "$f" "${tests[$i]}" "$status" \
    $(($(date +%s) - start)))")
  echo "${results[-1]}"
done

echo
printf '%-3s %-62s %-32s %-40s %-17s %5s\n' id mutation file tests result time
printf '%s\n' "${results[@]}"
echo
if [ $bad -eq 0 ]; then
  echo "all ${#results[@]} mutations killed"
  exit 0
fi
echo "$bad of ${#results[@]} mutations not killed (logs in $log)"
exit 1
