# strider_base: the bottom layer, which every other folder may include and
# which includes nothing of the project's: Status and StatusOr (the error type
# every layer returns instead of throwing), the enum name tables and StrFormat.
# Header-only and dependency-free.
add_library(strider_base INTERFACE)
target_include_directories(strider_base INTERFACE ${PROJECT_SOURCE_DIR})
