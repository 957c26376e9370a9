#pragma once
/// \file
/// The shipped models of `confidence_radius`.

#include <dpb/core/constant_radius.hpp>
#include <dpb/core/design_radius.hpp>
#include <dpb/core/scaled.hpp>
#include <dpb/core/theorem1_radius.hpp>
