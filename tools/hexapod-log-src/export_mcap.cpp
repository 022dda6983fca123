// hexapod-log export --format mcap: every topic (or --topic) of a recording as MCAP, for the
// robotics viewers (Foxglove, PlotJuggler): one channel per topic with the stored type as an
// `omgidl` schema (IDL text rebuilt from the TypeObjects), the samples' CDR bytes unchanged,
// log_time the reception time and publish_time the DDS source time.
#include <fmt/format.h>

#include <fstream>

#include "commands.hpp"
#include "mcap_writer.hpp"

#ifndef HEXAPOD_VERSION
#define HEXAPOD_VERSION "unknown"
#endif

namespace hexapod::log {

int exportMcap(const Options& o) {
  if (o.output.empty() || o.output == "-") {
    fmt::print(stderr, "hexapod-log export: --format mcap needs -o FILE.mcap (binary output)\n");
    return 2;
  }
  if (!o.fields.empty()) {
    fmt::print(stderr,
               "hexapod-log export: --fields selects CSV / JSON columns; an MCAP file "
               "holds whole samples (leave --fields out)\n");
    return 2;
  }
  Recording rec(o.path);
  std::ofstream file(o.output, std::ios::binary | std::ios::trunc);
  if (!file) {
    fmt::print(stderr, "hexapod-log export: cannot write {}\n", o.output);
    return 1;
  }
  McapWriter mcap(file, "hexapod-log " HEXAPOD_VERSION);
  std::map<std::string, std::uint16_t> schemas;   // by type name (0: none usable)
  std::map<std::string, std::uint16_t> channels;  // by topic
  std::vector<std::string> without_schema;
  rec.forEachSample(
      o.range, [&](const std::string& topic) { return o.topic.empty() || topic == o.topic; },
      [&](const pb::Sample& s, double) {
        auto ch = channels.find(s.topic());
        if (ch == channels.end()) {
          auto sc = schemas.find(s.type_name());
          if (sc == schemas.end()) {
            std::uint16_t id = 0;
            if (const auto* dec = rec.decoder(s.type_name())) {
              id = mcap.addSchema(s.type_name(), "omgidl", dec->idl());
            } else {
              without_schema.push_back(s.type_name() + ": " + rec.why(s.type_name()));
            }
            sc = schemas.emplace(s.type_name(), id).first;
          }
          ch = channels
                   .emplace(s.topic(), mcap.addChannel(sc->second, s.topic(), "cdr",
                                                       {{"dds_type", s.type_name()}}))
                   .first;
        }
        mcap.addMessage(ch->second, static_cast<std::uint32_t>(s.sequence()),
                        static_cast<std::uint64_t>(s.reception_ns()),
                        static_cast<std::uint64_t>(s.source_ns()), s.payload());
        return true;
      });
  const bool ok = mcap.finish();
  file.close();
  for (const auto& is : rec.issues()) fmt::print(stderr, "hexapod-log: {}\n", is.describe());
  for (const auto& w : without_schema)
    fmt::print(stderr, "hexapod-log export: no schema for {} (its channel has schema 0)\n", w);
  if (!ok || !file) {
    fmt::print(stderr, "hexapod-log export: writing {} failed\n", o.output);
    return 1;
  }
  if (mcap.messages() == 0) {
    fmt::print(stderr, "hexapod-log export: {}\n",
               o.topic.empty() ? "no samples in the time range" : noTopic(rec, o.topic));
    return 1;
  }
  fmt::print(stderr, "hexapod-log export: {} messages on {} channels -> {}\n", mcap.messages(),
             channels.size(), o.output);
  return 0;
}

}  // namespace hexapod::log
