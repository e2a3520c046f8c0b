// The translation unit that owns the test programs' precompiled headers
// (tests/CMakeLists.txt, DISSEL_PRECOMPILED_HEADERS): the headers themselves are the content.
