-- SPDX-License-Identifier: MIT
-- wrk script for tests/server/load_test.sh: counts answers outside 2xx in every thread
-- (wrk's own "Non-2xx or 3xx" line lets 3xx pass) and prints one summary line per
-- figure for the shell script to read.
local threads = {}

function setup(thread)
  table.insert(threads, thread)
end

function init(args)
  non2xx = 0
end

function response(status, headers, body)
  if status < 200 or status > 299 then
    non2xx = non2xx + 1
  end
end

function done(summary, latency, requests)
  local bad = 0
  for _, thread in ipairs(threads) do
    bad = bad + thread:get("non2xx")
  end
  local e = summary.errors
  io.write(string.format("volsig: requests %d\n", summary.requests))
  io.write(string.format("volsig: non-2xx %d\n", bad))
  io.write(string.format("volsig: socket errors %d\n", e.connect + e.read + e.write + e.timeout))
end
