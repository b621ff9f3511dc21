# A standalone firmware-style project that uses the installed tfgen package:
#   cmake -S examples/embedded -B build-embedded -DCMAKE_PREFIX_PATH=<tfgen prefix>
#   cmake --build build-embedded && build-embedded/firmware
cmake_minimum_required(VERSION 3.18)
project(tfgen_embedded_example LANGUAGES C)

find_package(tfgen REQUIRED)
tfgen_add_controller(plant_ctl N 3 RHO 3 KNOWN a0=0 LANG c SCALAR float)

add_executable(firmware main.c)
set_target_properties(firmware PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(firmware PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(firmware PRIVATE plant_ctl)
