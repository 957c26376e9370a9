#pragma once
/// \file
/// The questionnaire of a study: Likert items, their wording and anchors, and when each is asked.
/// The defaults are the paper's Q1, Q2 and Q3 (§8.1.7).

#include <dpb/core/error.hpp>

#include <cstddef>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace dpb::study {

/// When an item is asked within a condition (the paper's schedule: Q2 after each query, Q3 after
/// each batch, Q1 at the end after the best trajectory under the learned θ̂ has been shown).
enum class moment {
  after_query,     ///< after every answered query
  after_batch,     ///< after the last query of every batch (and its after_query items)
  after_condition  ///< once, at the end of the condition (after the best trajectory is shown)
};

/// The name of a moment as study files and the database write it.
inline std::string_view name_of(moment m) noexcept {
  switch (m) {
    case moment::after_query: return "after_query";
    case moment::after_batch: return "after_batch";
    case moment::after_condition: return "after_condition";
  }
  return "after_query";
}

/// The moment named `name` ("after_query", "after_batch", "after_condition").
inline moment moment_named(std::string_view name) {
  for (moment m : {moment::after_query, moment::after_batch, moment::after_condition})
    if (name_of(m) == name) return m;
  dpb::detail::fail("dpb::study::moment_named", "name = \"", name,
                    "\" must be after_query, after_batch or after_condition");
}

/// One Likert item: answered with an integer in [1, points]; `low` labels 1 and `high` labels
/// `points`.
struct likert_item {
  std::string id;                         ///< short, unique within the questionnaire: "Q1"
  std::string text;                       ///< the statement or question shown
  int points = 7;                         ///< the scale has the values 1, …, points (2 ≤ points ≤ 11)
  std::string low = "Strongly disagree";  ///< the anchor of 1
  std::string high = "Strongly agree";    ///< the anchor of `points`
  moment when = moment::after_query;

  friend bool operator==(const likert_item&, const likert_item&) = default;
};

/// The paper's three items with its wording and 7-point anchors (§8.1.7):
/// Q1 at the end of a condition, Q2 after each query, Q3 after each batch.
inline std::vector<likert_item> paper_questionnaire() {
  return {
      {"Q1", "The robot behavior matched how I wanted the task to be done.", 7, "Strongly disagree",
       "Strongly agree", moment::after_condition},
      {"Q2", "It was easy to choose a preferred trajectory in the comparison query.", 7, "Strongly disagree",
       "Strongly agree", moment::after_query},
      {"Q3", "Is there any change in your optimal trajectory while interacting with the robot?", 7,
       "Strongly disagree", "Strongly agree", moment::after_batch},
  };
}

/// Throws dpb::invalid_argument naming the item for an empty or repeated id, empty text or
/// anchors, or points outside [2, 11].
inline void check_questionnaire(const std::vector<likert_item>& items) {
  constexpr std::string_view who = "dpb::study::check_questionnaire";
  std::set<std::string> ids;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const likert_item& q = items[i];
    if (q.id.empty()) dpb::detail::fail(who, "item ", i + 1, " has an empty id");
    if (!ids.insert(q.id).second) dpb::detail::fail(who, "item ", i + 1, ": id \"", q.id, "\" is used twice");
    if (q.text.empty()) dpb::detail::fail(who, "item \"", q.id, "\" has an empty text");
    if (q.points < 2 || q.points > 11)
      dpb::detail::fail(who, "item \"", q.id, "\": points = ", q.points, " must be in [2, 11]");
    if (q.low.empty() || q.high.empty()) dpb::detail::fail(who, "item \"", q.id, "\" needs both anchors");
  }
}

}  // namespace dpb::study
