# Test support shared by unit-test binaries. The allocation counter replaces the global
# operator new/delete, so it is an OBJECT library: its object is always linked, never dropped
# the way an unreferenced archive member would be.
add_library(hexapod_test_allocation_counter OBJECT allocation_counter.cpp)
add_library(hexapod::test_allocation_counter ALIAS hexapod_test_allocation_counter)
target_include_directories(hexapod_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
