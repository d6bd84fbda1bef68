# bench/run.sh drives these: the bare plastic-arithmetic kernel (the shading ceiling).
add_executable(tessera_bench_bare bare_kernel.cpp)
target_link_libraries(tessera_bench_bare PRIVATE tessera_vk tessera_spirv)

# bench/compile_times.sh: SL -> SPIR-V and pipeline-creation times of the seed shaders.
add_executable(tessera_bench_compile_times compile_times.cpp)
target_link_libraries(tessera_bench_compile_times PRIVATE tessera_slc tessera_vk tessera_spirv)
