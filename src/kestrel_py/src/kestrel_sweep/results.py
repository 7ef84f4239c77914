"""The sweep's results as they come: one JSON line per finished flight, appended and
flushed to disk at once, so a sweep killed at any moment keeps every flight it
finished (a line cut short by the kill is ignored, and that flight flown again)."""
import json
import os


class ResultsFile:
    def __init__(self, path):
        self.path = path
        self.rows = {}
        if os.path.exists(path):
            with open(path) as f:
                for line in f:
                    try:
                        row = json.loads(line)
                    except ValueError:
                        continue  # cut short by a kill
                    if isinstance(row, dict) and 'id' in row:
                        self.rows[row['id']] = row
        self._file = open(path, 'a')
        if self._file.tell() > 0:
            with open(path, 'rb') as f:
                f.seek(-1, os.SEEK_END)
                if f.read(1) != b'\n':
                    self._file.write('\n')  # end the line a kill cut short, so the next one stands alone

    def add(self, row):
        self.rows[row['id']] = row
        self._file.write(json.dumps(row) + '\n')
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self):
        self._file.close()
