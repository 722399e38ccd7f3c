#!/usr/bin/env bash
# The README's walk through the service, from a key to a remaining life: a
# key for tenant acme, a cmm-lift asset, a minute of recorded work uploaded,
# the run polled until it is done, the remaining life of each hot spot and
# the dashboard link.
#
# Run it from the repository root while `hydrotwin serve` runs in another
# terminal started in the same directory (both then use ./hydrotwin.db):
#
#     docs/quickstart.sh
#
# Needs bash, curl and jq. Settings (environment):
#   HYDROTWIN           the binary (default: hydrotwin on PATH)
#   HYDROTWIN_URL       the service (default: http://127.0.0.1:8080)
#   HYDROTWIN_DATABASE  the service's database (default: sqlite://hydrotwin.db)
#
# services/tests/quickstart.rs runs this script against a real server and
# checks that the README shows the steps below exactly.
set -euo pipefail

for tool in curl jq; do
  command -v "$tool" >/dev/null || { echo "quickstart: $tool is missing (apt-get install -y $tool)" >&2; exit 1; }
done

# README steps begin
HYDROTWIN="${HYDROTWIN:-hydrotwin}"
URL="${HYDROTWIN_URL:-http://127.0.0.1:8080}"
DATABASE="${HYDROTWIN_DATABASE:-sqlite://hydrotwin.db}"
api() { curl -sS --fail-with-body -H "Authorization: Bearer $KEY" "$@"; }

# 1. An API key for tenant acme, made in the service's database (printed once).
KEY=$("$HYDROTWIN" keys create --tenant acme --database "$DATABASE")

# 2. An asset: one cmm-lift machine in the field; the answer carries its id.
ASSET=$(api -H 'Content-Type: application/json' \
  -d '{"machine":"cmm-lift","serial":"SN-1","commissioned":"2025-03-01","hours_per_day":8}' \
  "$URL/api/v1/assets" | jq -r .id)

# 3. A minute of its telemetry (ten lifts of 0-120 % of the rated cassette);
#    202 and the id of the run simulating it.
RUN=$(api -H 'Content-Type: text/csv' --data-binary @tests/data/cmm-lift-work-60s.csv \
  "$URL/api/v1/assets/$ASSET/duty-cycles" | jq -r .run_id)

# 4. The run goes queued, running, then done (or failed, with a message).
while STATUS=$(api "$URL/api/v1/runs/$RUN" | jq -r .status) && [[ $STATUS == queued || $STATUS == running ]]; do
  sleep 1
done
echo "asset $ASSET, run $RUN: $STATUS"

# 5. The remaining life of each hot spot: Miner damage so far, operating hours
#    left at the recent damage rate, and the day they run out.
api "$URL/api/v1/assets/$ASSET/life" | jq -r '.hot_spots[] | "\(.hot_spot): damage \(.damage), " +
  if .remaining_hours == null then "no damage accrues" else
  "remaining \(.remaining_hours | floor) h, end of life \(.end_of_life // "more than 10000 years away")" end'

# 6. The same on the dashboard: open this link (it opens a session; the cookie holds its token, not the key).
echo "dashboard: $URL/?key=$KEY"
# README steps end

[ "$STATUS" = done ] || { api "$URL/api/v1/runs/$RUN" >&2; exit 1; }
