# strider_status: the error type that every layer returns instead of throwing.
# Header-only and dependency-free, so that env/ may use it without depending on
# the rest of common/.
add_library(strider_status INTERFACE)
target_include_directories(strider_status INTERFACE ${PROJECT_SOURCE_DIR})
