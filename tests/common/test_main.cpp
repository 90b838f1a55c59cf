// The entry point of every test program (tests/CMakeLists.txt): Boost.Test's main() and the
// master test suite, compiled once and linked into each tests/<folder>/*_test.cpp program, so
// that those sources define no BOOST_TEST_MODULE of their own and share one precompiled
// header. A program's test cases are registered by its own source (BOOST_AUTO_TEST_CASE).
#define BOOST_TEST_MODULE flextrack
#include <boost/test/unit_test.hpp>
