#pragma once
// The study database's contents as plain tables: what `dpb-study export` writes as CSV and what
// `dpb-study analyze` reads. One row per participant, answer, questionnaire response, experimenter
// event and learner estimate (docs/study.md, "Export").

#include <dpb/study/questionnaire.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dpb::study_tool {

struct participant_row {
  std::int64_t participant = 0;  // 0-based number, in the order of enrolment
  std::string label;             // the experimenter's label ("P01"), unique
  std::string order;             // the condition names in the order met, joined by ';'
  std::string status;            // "active" or "finished"
  bool simulated = false;
  std::string theta_before;      // simulated only: θ* before the change, numbers joined by ' '
  std::string theta_after;       // simulated only: θ* from the change on
  std::int64_t change_batch = -1;  // simulated only: the batch θ* changes at (−1: never)
  std::int64_t created_ms = 0;   // Unix time in ms
};

struct answer_row {
  std::int64_t participant = 0;
  std::string condition;         // the condition's name
  std::int64_t position = 0;     // the condition's place in the participant's order, from 0
  std::int64_t item = 0;         // the item's index within the condition
  std::int64_t batch = 0;
  std::int64_t query = 0;        // place in the batch as shown
  std::int64_t iteration = 0;    // batch · b + query
  std::int64_t trajectory_a = 0;
  std::int64_t trajectory_b = 0;
  std::int64_t label = 0;        // 1: A preferred, 0: B
  double response_ms = 0.0;
  std::int64_t recorded_ms = 0;
  bool a_on_right = false;       // A was shown on the right (B on the left)
};

struct response_row {
  std::int64_t participant = 0;
  std::string condition;
  std::int64_t position = 0;
  std::int64_t item = 0;
  std::int64_t batch = -1;       // −1 for an item asked at the end of the condition
  std::int64_t query = -1;       // the query it follows (after_query items), else −1
  std::string question;          // the item's id ("Q2")
  std::string when;              // after_query, after_batch or after_condition
  std::int64_t value = 0;
  std::int64_t recorded_ms = 0;
};

struct event_row {
  std::int64_t participant = 0;
  std::string condition;         // the condition current when it was recorded ("" once finished)
  std::int64_t position = 0;
  std::int64_t item = 0;         // the item current when it was recorded
  std::int64_t batch = -1;       // the batch of that item, or −1
  std::string kind;              // environment_changed, paused, resumed, note
  std::string text;
  std::int64_t recorded_ms = 0;
};

struct estimate_row {
  std::int64_t participant = 0;
  std::string condition;
  std::int64_t batch = 0;        // θ̂ after this batch was told
  std::string theta_hat;         // numbers joined by ' '
};

struct study_tables {
  std::string study;                        // the study's name
  std::vector<std::string> conditions;      // in the study's order
  std::vector<dpb::study::likert_item> questionnaire;
  std::int64_t batches = 0;
  std::int64_t batch_size = 0;
  std::vector<participant_row> participants;
  std::vector<answer_row> answers;          // ordered by participant, position, item
  std::vector<response_row> responses;      // ordered by participant, position, item
  std::vector<event_row> events;            // ordered by participant, then as recorded
  std::vector<estimate_row> estimates;      // ordered by participant, condition position, batch
};

// `text` as one CSV field: as it is, or — when it holds a comma, a double quote, CR or LF — in
// double quotes with every quote doubled (RFC 4180).
std::string csv_field(std::string_view text);

// Writes participants.csv, answers.csv, responses.csv, events.csv and estimates.csv into `dir`
// (created if missing), each with a header line, one row per table row, numbers in the shortest
// decimal form that reads back exactly, text fields quoted as RFC 4180 says when needed; and
// study.csv (one row: study, conditions joined by ';', batches, batch_size) and questionnaire.csv
// (one row per item: id, text, points, low, high, when), so the export describes its own design.
// Columns are the fields above in their order; a bool is 1 or 0 (docs/study-analysis.md).
void write_csv(const study_tables& tables, const std::filesystem::path& dir);

}  // namespace dpb::study_tool
