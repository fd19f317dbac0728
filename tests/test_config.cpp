#include "support/no_allocation.hpp"

#include <catch2/catch.hpp>

#include "kickdyn/kickdyn.hpp"

#include <limits>
#include <set>
#include <string>
#include <vector>

using kickdyn::Status;

namespace {
void* volatile escapedPointer = nullptr;
}

TEST_CASE("status names are unique snake_case", "[config]") {
  std::set<std::string> names;
  constexpr int last = static_cast<int>(Status::JointRatesExceeded);
  for (int i = 0; i <= last; ++i) {
    const std::string name(kickdyn::statusName(static_cast<Status>(i)));
    CHECK(name != "unknown");
    for (char c : name) {
      CHECK(((c >= 'a' && c <= 'z') || c == '_'));
    }
    names.insert(name);
  }
  CHECK(names.size() == static_cast<std::size_t>(last) + 1);
  // A status appended after the last one named here must be added to this test (its name would not be "unknown").
  CHECK(kickdyn::statusName(static_cast<Status>(last + 1)) == "unknown");
  CHECK(kickdyn::statusName(Status::Ok) == "ok");
}

TEMPLATE_TEST_CASE("isFinite rejects NaN and Inf", "[config]", float, double) {
  CHECK(kickdyn::isFinite(TestType(1)));
  CHECK_FALSE(kickdyn::isFinite(std::numeric_limits<TestType>::quiet_NaN()));
  CHECK_FALSE(kickdyn::isFinite(std::numeric_limits<TestType>::infinity()));
  CHECK_FALSE(kickdyn::isFinite(-std::numeric_limits<TestType>::infinity()));
}

TEST_CASE("the allocation guard sees both operator new and Eigen's heap", "[config][allocation]") {
  {
    kickdyn::test::NoAllocationScope scope;
    Eigen::Matrix3d fixed = Eigen::Matrix3d::Identity() * 2.0;
    CHECK(fixed(0, 0) == 2.0);
    CHECK(scope.violations() == 0);
  }
  {
    kickdyn::test::NoAllocationScope scope;
    Eigen::MatrixXd dynamic(4, 4);
    dynamic.setZero();
    CHECK(scope.violations() >= 1);
  }
  {
    kickdyn::test::NoAllocationScope scope;
    std::vector<int> values(16, 1);
    escapedPointer = values.data();  // observable, so the compiler may not elide the allocation
    CHECK(values.size() == 16);
    CHECK(scope.violations() >= 1);
  }
}
