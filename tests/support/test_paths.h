// Paths the tests need (test data, the built CLI), generated at configure time into one
// translation unit (test_paths.cc.in) so that test objects do not compile absolute paths in.
#pragma once

namespace safefall::testing {

const char* TestDataDir();     // tests/data
const char* SafefallBinary();  // the built `safefall` executable

}  // namespace safefall::testing
