//! Cross-crate integration tests of the serialink workspace (`integration/`). Their helpers —
//! reference files and cases, the map from reference keys to the calls that compute them,
//! relative error, random robots — are in the test kit (`crates/test-kit`).
