# The version has one source, pyproject.toml's [project] version (what the wheel is named by);
# CMake reads it from there before project(), so the C++ package (iaofcConfigVersion.cmake) and
# the extension (iaofc._core.__version__, iaofc.__version__) carry the same number.
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/../pyproject.toml" _iaofc_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"" LIMIT_COUNT 1)
if(NOT _iaofc_version_line)
  message(FATAL_ERROR "pyproject.toml: no line version = \"X.Y.Z\" (the one source of iaofc's version)")
endif()
string(REGEX REPLACE "^version = \"([0-9.]+)\".*" "\\1" IAOFC_VERSION "${_iaofc_version_line}")
unset(_iaofc_version_line)
