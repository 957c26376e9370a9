// dpb.env.Tosser, when the module is built with MuJoCo.

#ifdef DPB_PYTHON_TOSSER
#include "env_common.hpp"

#include <dpb/env/tosser.hpp>

namespace dpb::python {

void bind_tosser(py::module_& m) {
  bind_environment<dpb::env::tosser>(
      m, "Tosser",
      "The Tosser environment (paper §6) on MuJoCo: a hand throws a ball towards two baskets; features\n"
      "horizontal range, maximum altitude, flips and basket distance (docs/env/tosser.md).");
}

}  // namespace dpb::python
#endif
