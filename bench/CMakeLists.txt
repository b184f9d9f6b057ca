# Benchmarks are programs, not tests: build them with the project, run them with bench/run.sh,
# which stores a result file per run under bench/results/.
add_executable(bench_modal bench_modal.c)
target_link_libraries(bench_modal PRIVATE gearrotor)
