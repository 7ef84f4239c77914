// LCM's event-log reader (lcm::LogFile, what lcm-logplayer reads with) with
// the one check it lacks: before each event it looks at the event's header
// and stops where the header claims more bytes than the file has left (a
// log cut short by a crash or a full disk, or a corrupted length), instead
// of handing the length to LCM, which would try to allocate it. Bytes that
// are no event are skipped to the next sync word, as LCM's reader does, and
// counted (skippedBytes); what is left unread is reported (unreadBytes),
// never a crash.
#pragma once
#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace kestrel_record {

class CheckedLogReader {
 public:
  // Throws std::runtime_error naming the path when it cannot be opened.
  explicit CheckedLogReader(const std::string& path);

  // The next whole event (valid until the next call), or null at the end
  // of the log or at an event the file does not hold whole.
  const lcm::LogEvent* next();

  int64_t fileBytes() const { return file_bytes_; }
  // Bytes after the last whole event read: 0 for a log read to its end.
  int64_t unreadBytes() const { return unread_bytes_; }
  // Bytes between events that were not an event (corruption LCM's reader
  // skipped to find the next sync word).
  int64_t skippedBytes() const { return skipped_bytes_; }
  // Events whose header was whole but LCM's reader refused (one followed
  // by garbage): counted in skippedBytes with the garbage.
  int64_t refusedEvents() const { return refused_events_; }
  // Why reading stopped before the end ("" when it did not).
  const std::string& stoppedBecause() const { return stopped_because_; }

 private:
  const lcm::LogEvent* end(int64_t unread, std::string why);  // stops reading: null
  std::unique_ptr<lcm::LogFile> log_;
  int64_t file_bytes_{0};
  int64_t unread_bytes_{0};
  int64_t skipped_bytes_{0};
  int64_t refused_events_{0};
  std::string stopped_because_;
  bool ended_{false};
};

}  // namespace kestrel_record
