#include "kestrel_record/checked_log_reader.hpp"

#include <cstdio>
#include <utility>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace kestrel_record {
namespace {

// lcm_eventlog.c: each event is the sync word, eventnum (int64), timestamp
// (int64), channel length (int32), data length (int32), all big-endian,
// then the channel and the data.
constexpr uint32_t kSyncWord = 0xEDA1DA01u;
constexpr int kHeaderBytes = 4 + 8 + 8 + 4 + 4;

uint32_t bigEndian32(const unsigned char* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) | (static_cast<uint32_t>(p[2]) << 8) |
         static_cast<uint32_t>(p[3]);
}

}  // namespace

CheckedLogReader::CheckedLogReader(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path + ": no such log file");
  file_bytes_ = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  if (ec) throw std::runtime_error(path + ": cannot read its size: " + ec.message());
  log_ = std::make_unique<lcm::LogFile>(path, "r");
  if (!log_->good()) throw std::runtime_error(path + ": LCM cannot open it as an event log");
}

const lcm::LogEvent* CheckedLogReader::next() {
  if (ended_) return nullptr;
  FILE* f = log_->getFilePtr();
  for (;;) {
    const int64_t at = std::ftell(f);
    const int64_t left = file_bytes_ - at;
    unsigned char header[kHeaderBytes];
    const size_t got = std::fread(header, 1, sizeof(header), f);
    if (got == 0) return end(0, "");
    if (got == sizeof(header) && bigEndian32(header) == kSyncWord) {
      const int64_t channel = static_cast<int32_t>(bigEndian32(header + 20));
      const int64_t data = static_cast<int32_t>(bigEndian32(header + 24));
      if (channel <= 0 || channel >= 1000 || data < 0 || kHeaderBytes + channel + data > left)
        return end(left, "the event at byte " + std::to_string(at) + " claims " + std::to_string(channel) + " + " +
                             std::to_string(data) + " bytes of channel and data, the file has " +
                             std::to_string(left - kHeaderBytes) + " left (a log cut short, or a corrupted header)");
      std::fseek(f, at, SEEK_SET);
      const lcm::LogEvent* e = log_->readNextEvent();  // a whole event, its header checked
      if (e != nullptr) return e;
      // LCM 1.3.1 also refuses an event followed by neither a sync word nor
      // the end of the file ("Invalid header after log data"): that event
      // goes with the bytes after it, skipped below.
      ++refused_events_;
    }
    // No event here: skip to the next sync word (as LCM's reader would, but
    // so that its header is checked above before LCM reads it).
    std::fseek(f, at + 1, SEEK_SET);
    uint32_t window = 0;
    int64_t read = 0;
    bool found = false;
    for (int c; !found && (c = std::fgetc(f)) != EOF;) {
      window = (window << 8) | static_cast<uint32_t>(c);
      found = ++read >= 4 && window == kSyncWord;
    }
    if (!found)
      return end(left, "the last " + std::to_string(left) + " bytes (from byte " + std::to_string(at) +
                           ") hold no whole event (a log cut short, or not an LCM log)");
    const int64_t sync_at = at + 1 + read - 4;
    skipped_bytes_ += sync_at - at;
    std::fseek(f, sync_at, SEEK_SET);
  }
}

const lcm::LogEvent* CheckedLogReader::end(int64_t unread, std::string why) {
  ended_ = true;
  unread_bytes_ = unread;
  stopped_because_ = std::move(why);
  return nullptr;
}

}  // namespace kestrel_record
