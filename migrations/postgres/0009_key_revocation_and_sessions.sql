-- API keys can be revoked (kept, with the time, so `keys list` shows them)
-- and a tenant admin key may list, create and revoke its tenant's keys
-- (0 or 1). A key's public id is the first 16 hex digits of its SHA-256.
ALTER TABLE api_keys ADD COLUMN revoked_ms BIGINT;
ALTER TABLE api_keys ADD COLUMN admin BIGINT NOT NULL DEFAULT 0;

-- Dashboard sessions: the cookie holds a random token whose SHA-256 is kept
-- here, never the API key. A session ends at its expiry, at logout
-- (revoked_ms) and with the key it was opened with.
CREATE TABLE dashboard_sessions (
    token_sha256 TEXT PRIMARY KEY,
    key_sha256 TEXT NOT NULL REFERENCES api_keys(key_sha256) ON DELETE CASCADE,
    tenant_id TEXT NOT NULL REFERENCES tenants(id) ON DELETE CASCADE,
    created_ms BIGINT NOT NULL,
    expires_ms BIGINT NOT NULL,
    revoked_ms BIGINT
);
CREATE INDEX dashboard_sessions_key ON dashboard_sessions (key_sha256);
