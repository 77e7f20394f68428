#include "sil/trace.hpp"

#include <cstdio>
#include <ostream>

#include "firmware/vehicle_params.hpp"

namespace sftc::sil {

std::vector<std::string> trace_columns() {
  std::vector<std::string> cols{"t"};
  for (int i = 1; i <= 22; ++i) cols.push_back("x" + std::to_string(i));
  for (const char* prefix : {"u_", "rho_", "pref_", "rhohat_", "zr_"}) {
    for (const char* corner : kCornerNames) cols.push_back(std::string(prefix) + corner);
  }
  for (const char* a : {"acc_z", "acc_theta", "acc_phi"}) cols.emplace_back(a);
  return cols;
}

void write_trace_csv(std::ostream& out, const Trace& trace) {
  const auto cols = trace_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << '\n';
  char buf[32];
  const auto put = [&](double v) {
    // %.17g round-trips a double exactly, so traces can be compared bit for bit.
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    out << buf;
  };
  for (const TraceRow& r : trace) {
    std::snprintf(buf, sizeof buf, "%.17g", r.t_s);
    out << buf;
    for (double v : r.x) put(v);
    for (const auto* group : {&r.spool_cmd_m, &r.rho, &r.pressure_ref_pa, &r.rho_hat, &r.road_m}) {
      for (double v : *group) put(v);
    }
    for (double v : r.body_accel) put(v);
    out << '\n';
  }
}

}  // namespace sftc::sil
