// dpb.env.Avoiding, when the module is built with OMPL, CGAL and Embree.

#ifdef DPB_PYTHON_AVOIDING
#include "env_common.hpp"

#include <dpb/env/avoiding.hpp>

namespace dpb::python {

void bind_avoiding(py::module_& m) {
  bind_environment<dpb::env::avoiding>(
      m, "Avoiding",
      "The Avoiding environment (paper §6): a robot carries an object over a table past a laptop and a\n"
      "person, planned by RRT*; features height, laptop distance, path length and person distance\n"
      "(docs/env/avoiding.md).");
}

}  // namespace dpb::python
#endif
