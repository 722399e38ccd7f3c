-- An asset's telemetry is a timeline. One upload may be split into several
-- duty cycles (where its samples stop for longer than the gap limit):
-- `upload_id` is the id of the upload's first duty cycle, on every duty
-- cycle of it, so a retry with the upload's Idempotency-Key answers all of
-- their runs. Duty cycles stored before this column are each an upload of
-- their own (NULL).
ALTER TABLE duty_cycles ADD COLUMN upload_id TEXT;
CREATE INDEX duty_cycles_upload ON duty_cycles (upload_id);
-- The duty cycles of an asset in time order: every upload is checked
-- against those it would overlap.
CREATE INDEX duty_cycles_timeline ON duty_cycles (asset_id, start_s);
