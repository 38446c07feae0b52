#include "validate/report.hpp"

#include "text.hpp"

namespace mra::host::validate {

void Report::line(const std::string& name, const Verdict& v) {
  const char* tag = v.status == Status::kPass   ? "PASS"
                    : v.status == Status::kWarn ? "WARN"
                                                : "FAIL";
  (v.status == Status::kPass ? passed_ : v.status == Status::kWarn ? warned_ : failed_)++;
  // Details quote plugin texts and file names: one printable line each.
  out_ << tag << "  " << name << ": " << printable(v.detail, 2000);
  if (v.seconds >= 0) out_ << " (" << seconds_text(v.seconds) << ")";
  out_ << std::endl;
}

int Report::finish() {
  out_ << passed_ << " passed, " << warned_ << " warned, " << failed_ << " failed" << std::endl;
  return failed_ > 0 ? 1 : 0;
}

}  // namespace mra::host::validate
