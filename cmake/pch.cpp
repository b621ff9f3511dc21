// The translation unit of tfgen_pch (cmake/build_speed.cmake): the target
// whose precompiled header every other target of the build reuses.
