# A 32-bit x86 build on an x86-64 Debian host: gcc -m32 (gcc-multilib,
# g++-multilib) with the i386 multiarch libraries (libzstd-dev:i386,
# libgtest-dev:i386). scripts/test.sh uses it for the 32-bit decoder stage:
#   cmake -S . -B build/i386 --toolchain scripts/i386-toolchain.cmake
# SSE2 arithmetic, not x87: x87 keeps intermediates in extended precision,
# which spec §1.2 forbids and the floating-point guard refuses.
set(csrbf_i386_flags "-m32 -msse2 -mfpmath=sse")
set(CMAKE_C_FLAGS_INIT "${csrbf_i386_flags}")
set(CMAKE_CXX_FLAGS_INIT "${csrbf_i386_flags}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-m32")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-m32")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "-m32")
# Find the i386 packages' CMake configs and pkg-config files, not the host's.
set(CMAKE_LIBRARY_ARCHITECTURE i386-linux-gnu)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/i386-linux-gnu/pkgconfig:/usr/share/pkgconfig")
