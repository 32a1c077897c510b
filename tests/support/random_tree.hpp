// Random trees for tests: the library's synthetic models under the test namespace.
#pragma once

#include "colloco/model/synthetic.hpp"

namespace colloco::test {
using colloco::RandomTreeOptions;
using colloco::randomTreeUrdf;
using colloco::randomVector;
}  // namespace colloco::test
