# fling_set_arch(TARGET ARCH): compiles TARGET, and through its interface everything that links it, with
# -march=ARCH. PUBLIC because Eigen's vector width and alignment follow the flag: objects built with and
# without it must not meet. ARCH "none" (or empty) leaves the compiler's default. The build records ARCH as
# FLING_ARCH_NAME (fling::build_arch()), so every summary and benchmark says which instruction set ran.
include(CheckCXXCompilerFlag)
include(CheckCXXSourceRuns)

function(fling_set_arch target arch)
  if(arch STREQUAL "" OR arch STREQUAL "none")
    target_compile_definitions(${target} PRIVATE FLING_ARCH_NAME="none")
    return()
  endif()
  string(MAKE_C_IDENTIFIER "FLING_HAS_MARCH_${arch}" has_flag)
  check_cxx_compiler_flag("-march=${arch}" ${has_flag})
  if(NOT ${has_flag})
    message(FATAL_ERROR "FLING_ARCH=${arch}: ${CMAKE_CXX_COMPILER} does not accept -march=${arch} "
                        "(configure with -DFLING_ARCH=native, x86-64, another -march value, or none)")
  endif()
  # A baseline above what the building CPU has would build binaries whose tests die of SIGILL: say so here.
  if(arch MATCHES "^x86-64-v[34]$" AND NOT CMAKE_CROSSCOMPILING)
    set(CMAKE_REQUIRED_FLAGS "-march=${arch}")
    string(MAKE_C_IDENTIFIER "FLING_CPU_RUNS_${arch}" runs)
    check_cxx_source_runs("
      int main() {
        __builtin_cpu_init();
        return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") && __builtin_cpu_supports(\"bmi2\") ? 0 : 1;
      }" ${runs})
    unset(CMAKE_REQUIRED_FLAGS)
    if(NOT ${runs})
      message(FATAL_ERROR "FLING_ARCH=${arch}: this CPU lacks what ${arch} needs (AVX2, FMA, BMI2), so nothing built "
                          "here could run here; configure with -DFLING_ARCH=x86-64-v2 (portable, SSE4.2) or native")
    endif()
  endif()
  target_compile_options(${target} PUBLIC "-march=${arch}")
  target_compile_definitions(${target} PRIVATE FLING_ARCH_NAME="${arch}")
  # GCC 12's AVX and AVX-512 intrinsics (_mm512_undefined_pd: `__Y = __Y`) trip -Wmaybe-uninitialized in every
  # Eigen product: a false positive inside the compiler's own header.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(fling_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
  message(STATUS "fling: -march=${arch}")
endfunction()
