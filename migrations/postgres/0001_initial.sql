-- The service's store (PostgreSQL). Ids are random hex text made by the service;
-- times are milliseconds since the Unix epoch; floats are SI unless named.
CREATE TABLE tenants (
    id TEXT PRIMARY KEY,
    name TEXT NOT NULL UNIQUE,
    created_ms BIGINT NOT NULL
);

-- Only the SHA-256 of a key is kept.
CREATE TABLE api_keys (
    key_sha256 TEXT PRIMARY KEY,
    tenant_id TEXT NOT NULL REFERENCES tenants(id) ON DELETE CASCADE,
    created_ms BIGINT NOT NULL
);

-- Uploaded machine descriptions (built-ins are not stored).
CREATE TABLE machines (
    id TEXT PRIMARY KEY,
    tenant_id TEXT NOT NULL REFERENCES tenants(id) ON DELETE CASCADE,
    name TEXT NOT NULL,
    format TEXT NOT NULL,
    text TEXT NOT NULL,
    created_ms BIGINT NOT NULL,
    UNIQUE (tenant_id, name)
);

CREATE TABLE assets (
    id TEXT PRIMARY KEY,
    tenant_id TEXT NOT NULL REFERENCES tenants(id) ON DELETE CASCADE,
    machine TEXT NOT NULL,
    serial TEXT NOT NULL,
    commissioned TEXT NOT NULL,
    prior_damage DOUBLE PRECISION NOT NULL,
    allowed_damage DOUBLE PRECISION NOT NULL,
    hours_per_day DOUBLE PRECISION NOT NULL,
    created_ms BIGINT NOT NULL
);
CREATE INDEX assets_tenant ON assets (tenant_id);

-- Accepted telemetry: start (epoch s of the first sample) and the channels as JSON.
CREATE TABLE duty_cycles (
    id TEXT PRIMARY KEY,
    tenant_id TEXT NOT NULL REFERENCES tenants(id) ON DELETE CASCADE,
    asset_id TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
    start_s DOUBLE PRECISION NOT NULL,
    duration_s DOUBLE PRECISION NOT NULL,
    idempotency_key TEXT,
    channels TEXT NOT NULL,
    created_ms BIGINT NOT NULL,
    UNIQUE (tenant_id, idempotency_key)
);

-- One run (job) per duty cycle.
CREATE TABLE runs (
    id TEXT PRIMARY KEY,
    tenant_id TEXT NOT NULL REFERENCES tenants(id) ON DELETE CASCADE,
    asset_id TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
    duty_cycle_id TEXT NOT NULL REFERENCES duty_cycles(id) ON DELETE CASCADE,
    status TEXT NOT NULL CHECK (status IN ('queued', 'running', 'done', 'failed')),
    reason TEXT,
    progress DOUBLE PRECISION NOT NULL,
    summary TEXT,
    attempts BIGINT NOT NULL,
    created_ms BIGINT NOT NULL,
    started_ms BIGINT,
    finished_ms BIGINT
);
CREATE INDEX runs_status ON runs (status, created_ms);
CREATE INDEX runs_asset ON runs (asset_id);

-- Series of a run as little-endian f64 chunks: `time_s` and `hs:<hot spot>` (Pa).
CREATE TABLE series_chunks (
    run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    series TEXT NOT NULL,
    chunk BIGINT NOT NULL,
    data BYTEA NOT NULL,
    PRIMARY KEY (run_id, series, chunk)
);

-- Fatigue of an asset's hot spot after its latest duty cycle in time order.
CREATE TABLE fatigue_states (
    asset_id TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
    hot_spot TEXT NOT NULL,
    curve TEXT NOT NULL,
    state TEXT NOT NULL,
    last_start_s DOUBLE PRECISION NOT NULL,
    damage DOUBLE PRECISION NOT NULL,
    cycles DOUBLE PRECISION NOT NULL,
    PRIMARY KEY (asset_id, hot_spot)
);

-- Damage of an asset's hot spot after each duty cycle, in time order.
CREATE TABLE damage_history (
    asset_id TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
    hot_spot TEXT NOT NULL,
    run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    start_s DOUBLE PRECISION NOT NULL,
    operating_hours DOUBLE PRECISION NOT NULL,
    damage_increment DOUBLE PRECISION NOT NULL,
    damage DOUBLE PRECISION NOT NULL,
    PRIMARY KEY (asset_id, hot_spot, run_id)
);
