// dpb.env: Driver always; Tosser and Avoiding when the module is built with them.

#include "env_common.hpp"

#include <dpb/env/driver.hpp>

namespace dpb::python {

void bind_env(py::module_& m) {
  bind_environment<dpb::env::driver>(
      m, "Driver",
      "The Driver environment (paper §6): a car on a three-lane road next to another car; features lane,\n"
      "speed, heading and distance to the other car (docs/env/driver.md).");
  m.attr("has_tosser") = false;
  m.attr("has_avoiding") = false;
#ifdef DPB_PYTHON_TOSSER
  bind_tosser(m);
  m.attr("has_tosser") = true;
#endif
#ifdef DPB_PYTHON_AVOIDING
  bind_avoiding(m);
  m.attr("has_avoiding") = true;
#endif
}

}  // namespace dpb::python
