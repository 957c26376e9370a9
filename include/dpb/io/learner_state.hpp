#pragma once
/// \file
/// `dpb::save` and `dpb::load`: one way to keep and restore every learner (DPB and the
/// baselines), in the text format of dpb/io/state_format.hpp (docs/formats/state.md).

#include <dpb/io/state_format.hpp>

#include <concepts>
#include <istream>
#include <ostream>
#include <string_view>
#include <utility>

namespace dpb {

/// A learner whose whole state a `dpb::save` keeps and a `dpb::load` restores.
/// Requires: `L::state_kind`, the name written in the state's first line, and
/// `serialize(Archive&)`, which passes every field of the state, in order, to the archive's
/// `value` (a field), `check` (a setting that must match the loading learner's) and `object`
/// (a part with fields of its own); with `Archive::loading` it checks what it read.
/// Models: preference_bandit, bayesian_learner (so every paper baseline).
template <class L>
concept savable_learner = std::copy_constructible<L> && requires(L& l, io::state_writer& w, io::state_reader& r) {
  { L::state_kind } -> std::convertible_to<std::string_view>;
  l.serialize(w);
  l.serialize(r);
};

/// Writes the learner's whole state. A learner built with the same pool and policies that
/// `load`s it continues bit-identically: the same next batches, the same θ̂.
///
///     std::ofstream file("bandit.state");
///     dpb::save(bandit, file);
template <savable_learner L>
void save(const L& learner, std::ostream& out) {
  io::state_writer writer(L::state_kind);
  const_cast<L&>(learner).serialize(writer);  // a writer only reads the fields
  writer.finish(out);
}

/// Restores a state written by `save` into a learner built with the same pool and policies.
/// Throws dpb::format_error for a truncated, corrupt, other-version or other-kind state or a
/// value the learner cannot hold, and dpb::invalid_argument for a state of a learner with other
/// settings (dimension, pool size, options). The state is read into a copy that replaces the
/// learner only when everything passed, so on any error the learner is unchanged.
///
///     std::ifstream file("bandit.state");
///     dpb::load(bandit, file);
template <savable_learner L>
void load(L& learner, std::istream& in) {
  io::state_reader reader(in, L::state_kind);
  L loaded = learner;
  loaded.serialize(reader);
  reader.finish();
  learner = std::move(loaded);
}

}  // namespace dpb
