#include "kestrel_record/log_to_csv.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>
#include <vector>

#include "kestrel_record/checked_log_reader.hpp"
#include "kestrel_record/decoded_message.hpp"

namespace kestrel_record {

std::string linkOfChannel(const std::string& channel) {
  const size_t slash = channel.find('/');
  return slash == std::string::npos ? channel : channel.substr(slash + 1);
}

std::string vehicleOfChannel(const std::string& channel) {
  const size_t slash = channel.find('/');
  return slash == std::string::npos ? "" : channel.substr(0, slash);
}

bool ConversionSummary::clean() const {
  if (unread_bytes > 0 || skipped_bytes > 0) return false;
  for (const auto& l : links) {
    const TickAccount& t = l.second.ticks;
    if (t.lost() > 0 || t.duplicated() > 0 || t.outOfOrder() > 0 || l.second.undecodable > 0) return false;
  }
  return true;
}

nlohmann::json ConversionSummary::toJson() const {
  nlohmann::json j;
  j["log"] = log_path;
  j["vehicle"] = vehicle;
  j["events"] = events;
  j["bytes"] = file_bytes;
  j["unread_bytes"] = unread_bytes;
  j["skipped_bytes"] = skipped_bytes;
  j["refused_events"] = refused_events;
  if (!stopped_because.empty()) j["stopped_because"] = stopped_because;
  j["other_vehicles_events"] = other_vehicles;
  j["clean"] = clean();
  nlohmann::json links_json = nlohmann::json::object();
  for (const auto& [name, l] : links) {
    nlohmann::json k;
    k["channel"] = l.channel;
    k["type"] = l.type;
    k["messages"] = l.ticks.messages();
    k["first_tick"] = l.ticks.firstTick();
    k["last_tick"] = l.ticks.lastTick();
    k["lost"] = l.ticks.lost();
    k["duplicated"] = l.ticks.duplicated();
    k["out_of_order"] = l.ticks.outOfOrder();
    k["undecodable"] = l.undecodable;
    if (!l.first_problem.empty()) k["first_problem"] = l.first_problem;
    k["csv"] = l.type.empty() ? "" : name + ".csv";
    links_json[name] = k;
  }
  j["links"] = links_json;
  return j;
}

namespace {

// The columns of one channel: each field's name and how many cells it
// takes (the most any message of the log had).
struct Columns {
  std::vector<std::string> names;
  std::vector<bool> arrays;
  std::vector<size_t> widths;
  void widen(const DecodedMessage& m) {
    if (names.empty()) {
      for (const auto& f : m.fields) {
        names.push_back(f.name);
        arrays.push_back(f.array);
        widths.push_back(0);
      }
    }
    for (size_t i = 0; i < m.fields.size() && i < widths.size(); ++i)
      widths[i] = std::max(widths[i], m.fields[i].cells.size());
  }
  std::string header() const {
    std::string h = "log_utime";
    for (size_t i = 0; i < names.size(); ++i) {
      if (!arrays[i]) {
        h += "," + names[i];
        continue;
      }
      for (size_t k = 0; k < widths[i]; ++k) h += "," + names[i] + "_" + std::to_string(k);
    }
    return h;
  }
};

void writeRow(std::ofstream& out, int64_t utime, const DecodedMessage& m, const Columns& c) {
  std::string row = std::to_string(utime);
  for (size_t i = 0; i < c.widths.size(); ++i) {
    const std::vector<std::string>& cells = m.fields[i].cells;
    for (size_t k = 0; k < c.widths[i]; ++k) {
      row += ',';
      if (k < cells.size()) row += cells[k];  // empty where this message has fewer
    }
  }
  row += '\n';
  out << row;
}

}  // namespace

ConversionSummary convertLog(const std::string& log_path, const std::string& out_dir, const std::string& vehicle) {
  ConversionSummary s;
  s.log_path = log_path;
  std::map<std::string, Columns> columns;  // by channel
  std::set<std::string> vehicles;
  {
    // Pass 1: which vehicles, the columns, the ticks.
    CheckedLogReader reader(log_path);
    std::map<std::string, ConversionSummary> per_vehicle;
    DecodedMessage m;
    while (const lcm::LogEvent* e = reader.next()) {
      ++s.events;
      const std::string v = vehicleOfChannel(e->channel);
      vehicles.insert(v);
      if (!vehicle.empty() && v != vehicle) {
        ++s.other_vehicles;
        continue;
      }
      LinkSummary& l = per_vehicle[v].links[linkOfChannel(e->channel)];
      l.channel = e->channel;
      const std::string why = decodeMessage(static_cast<const uint8_t*>(e->data), e->datalen, m);
      if (why.empty() && !l.type.empty() && l.type != m.type) {
        if (l.undecodable++ == 0) l.first_problem = "a " + m.type + " on a channel of " + l.type;
        continue;
      }
      if (!why.empty()) {
        if (l.undecodable++ == 0) l.first_problem = why;
        continue;
      }
      l.type = m.type;
      l.ticks.add(m.tick);
      columns[e->channel].widen(m);
    }
    s.file_bytes = reader.fileBytes();
    s.unread_bytes = reader.unreadBytes();
    s.skipped_bytes = reader.skippedBytes();
    s.refused_events = reader.refusedEvents();
    s.stopped_because = reader.stoppedBecause();
    if (!vehicle.empty()) {
      if (vehicles.count(vehicle) == 0)
        throw std::runtime_error(log_path + ": no channel of vehicle '" + vehicle + "' (channels are VEHICLE/LINK)");
      s.vehicle = vehicle;
    } else if (vehicles.size() > 1) {
      std::string list;
      for (const auto& v : vehicles) list += (list.empty() ? "" : ", ") + (v.empty() ? std::string("(none)") : v);
      throw std::runtime_error(log_path + ": channels of several vehicles (" + list + "): choose one with --vehicle NAME");
    } else if (!vehicles.empty()) {
      s.vehicle = *vehicles.begin();
    }
    s.links = std::move(per_vehicle[s.vehicle].links);
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("--out " + out_dir + ": cannot create it: " + ec.message());
  {
    // Pass 2: the rows.
    std::map<std::string, std::unique_ptr<std::ofstream>> files;  // by channel
    for (const auto& [name, l] : s.links) {
      if (l.type.empty()) continue;
      const std::string path = out_dir + "/" + name + ".csv";
      auto f = std::make_unique<std::ofstream>(path);
      if (!*f) throw std::runtime_error("--out " + out_dir + ": cannot write " + path);
      *f << columns[l.channel].header() << '\n';
      files[l.channel] = std::move(f);
    }
    CheckedLogReader reader(log_path);
    DecodedMessage m;
    while (const lcm::LogEvent* e = reader.next()) {
      auto f = files.find(e->channel);
      if (f == files.end()) continue;
      if (!decodeMessage(static_cast<const uint8_t*>(e->data), e->datalen, m).empty()) continue;
      const LinkSummary& l = s.links.at(linkOfChannel(e->channel));
      if (m.type != l.type) continue;
      writeRow(*f->second, e->timestamp, m, columns[e->channel]);
    }
    for (auto& f : files) {
      f.second->flush();
      if (!*f.second) throw std::runtime_error("--out " + out_dir + ": writing " + f.first + "'s CSV failed (disk full?)");
    }
  }
  const std::string summary_path = out_dir + "/summary.json";
  std::ofstream j(summary_path);
  j << s.toJson().dump(2) << '\n';
  if (!j) throw std::runtime_error("--out " + out_dir + ": cannot write " + summary_path);
  return s;
}

}  // namespace kestrel_record
