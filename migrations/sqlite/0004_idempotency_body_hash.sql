-- An Idempotency-Key is bound to its tenant, asset and request body: the
-- SHA-256 (hex) of the body of the upload that first used the key. A reuse
-- of the key with another body or on another asset is refused. Duty cycles
-- stored before this column have no hash; their keys are bound to the asset
-- only.
ALTER TABLE duty_cycles ADD COLUMN body_sha256 TEXT;
