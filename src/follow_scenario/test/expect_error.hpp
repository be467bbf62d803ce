#pragma once
// Asserts that loading bad input fails with one line holding every expected part.
#include <gtest/gtest.h>

#include <string>

#include "follow_scenario/world.hpp"

namespace follow::scenario {

inline std::string data(const std::string& name) { return std::string(FOLLOW_TEST_DATA) + "/" + name; }

template <class Load>
void expect_error(const std::string& file, std::initializer_list<const char*> parts, Load&& load) {
  try {
    load(data(file));
    ADD_FAILURE() << file << " loaded";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
    for (const char* p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  }
}

}  // namespace follow::scenario
