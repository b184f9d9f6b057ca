#!/usr/bin/env bash
# Memory of a sweep against its number of points (issue 7: bounded by the chunk, not the sweep).
# The same sweep (7000-8000 rpm, 200 + 400 revolutions, so 401 Poincare samples and their rates per
# point) with 251 and with 1001 points, printed without --out (no figure, whose arrays would hold every
# sample while it is drawn). Kept in memory, the 750 extra points would add 750 x (2 x 8 x 401 + 8 x 256)
# B = 11 MB of samples; spilled to the temporary file, only their scalars and evidence stay (~1.3 kB
# each, 1 MB).
# Usage: bench/bench_memory.sh   (builds nothing: run bench/bench_w2.sh or cmake --build build-bench first)
cd "$(dirname "$0")/.."
B=./build-bench/gearrotor
for n in 251 1001; do
  step=$(python3 -c "print(1000 / ($n - 1))")
  # W2's coarse mesh (100 mm elements, 60 DOF; the example itself runs the fine model since W6).
  bench/harness.sh memory-$n -- $B sweep examples/paper-speed-sweep.yaml --set shafts.driver.element_length=100mm --set shafts.driven.element_length=100mm --set solver.step=5e-6 --param speed --from 7000 --to 8000 \
    --step "$step" --transient-revs 200 --revs 400 --jobs 2 > /tmp/mem-$n.log 2>&1
  grep -E "wall_s|peak_rss" /tmp/mem-$n.log | sed "s/^/$n points: /"
done
