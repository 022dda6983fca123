// The translation unit of a precompiled-header host target (cmake/HexapodBuildOptions.cmake):
// it only exists so that the target compiles its PCH once for the targets that reuse it.
