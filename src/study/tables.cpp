// The CSV export of the study tables (tables.hpp).

#include "tables.hpp"

#include <dpb/detail/text.hpp>
#include <dpb/io/detail/file.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>

namespace dpb::study_tool {

namespace {

/// A CSV file being assembled: fields are appended to the current line, `end` closes it.
class csv_text {
 public:
  explicit csv_text(std::string_view header) : text_(header) { text_ += '\n'; }

  csv_text& operator<<(std::string_view s) { return field(csv_field(s)); }
  csv_text& operator<<(const std::string& s) { return field(csv_field(s)); }
  csv_text& operator<<(const char* s) { return field(csv_field(s)); }
  csv_text& operator<<(double x) { return field(dpb::detail::shortest_decimal(x)); }
  csv_text& operator<<(bool b) { return field(b ? "1" : "0"); }
  template <class Int>
    requires(std::is_integral_v<Int> && !std::is_same_v<Int, bool>)
  csv_text& operator<<(Int i) {
    return field(std::to_string(i));
  }

  void end() {
    text_ += '\n';
    first_ = true;
  }
  const std::string& text() const noexcept { return text_; }

 private:
  csv_text& field(const std::string& f) {
    if (!first_) text_ += ',';
    text_ += f;
    first_ = false;
    return *this;
  }

  std::string text_;
  bool first_ = true;
};

}  // namespace

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

void write_csv(const study_tables& tables, const std::filesystem::path& dir) {
  constexpr std::string_view who = "dpb::study_tool::write_csv";
  auto save = [&](const char* name, const csv_text& csv) {
    dpb::io::detail::replace_file(dir / name, csv.text(), who);
  };

  csv_text study("study,conditions,batches,batch_size");
  std::string conditions;
  for (std::size_t i = 0; i < tables.conditions.size(); ++i) conditions += (i ? ";" : "") + tables.conditions[i];
  study << tables.study << conditions << tables.batches << tables.batch_size;
  study.end();
  save("study.csv", study);

  csv_text questionnaire("id,text,points,low,high,when");
  for (const auto& q : tables.questionnaire) {
    questionnaire << q.id << q.text << q.points << q.low << q.high << dpb::study::name_of(q.when);
    questionnaire.end();
  }
  save("questionnaire.csv", questionnaire);

  csv_text participants("participant,label,order,status,simulated,theta_before,theta_after,change_batch,created_ms");
  for (const participant_row& r : tables.participants) {
    participants << r.participant << r.label << r.order << r.status << r.simulated << r.theta_before << r.theta_after
                 << r.change_batch << r.created_ms;
    participants.end();
  }
  save("participants.csv", participants);

  csv_text answers(
      "participant,condition,position,item,batch,query,iteration,trajectory_a,trajectory_b,a_on_right,label,"
      "response_ms,recorded_ms");
  for (const answer_row& r : tables.answers) {
    answers << r.participant << r.condition << r.position << r.item << r.batch << r.query << r.iteration
            << r.trajectory_a << r.trajectory_b << r.a_on_right << r.label << r.response_ms << r.recorded_ms;
    answers.end();
  }
  save("answers.csv", answers);

  csv_text responses("participant,condition,position,item,batch,query,question,when,value,recorded_ms");
  for (const response_row& r : tables.responses) {
    responses << r.participant << r.condition << r.position << r.item << r.batch << r.query << r.question << r.when
              << r.value << r.recorded_ms;
    responses.end();
  }
  save("responses.csv", responses);

  csv_text events("participant,condition,position,item,batch,kind,text,recorded_ms");
  for (const event_row& r : tables.events) {
    events << r.participant << r.condition << r.position << r.item << r.batch << r.kind << r.text << r.recorded_ms;
    events.end();
  }
  save("events.csv", events);

  csv_text estimates("participant,condition,batch,theta_hat");
  for (const estimate_row& r : tables.estimates) {
    estimates << r.participant << r.condition << r.batch << r.theta_hat;
    estimates.end();
  }
  save("estimates.csv", estimates);
}

}  // namespace dpb::study_tool
