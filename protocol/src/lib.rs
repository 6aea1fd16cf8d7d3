//! `iadcs-protocol`: the Hyperion iADCS-100 command and telemetry set as the on-board computer
//! sees it, with its UART, CAN (ISO-TP) and UDP framings. `#![no_std]`, no allocator.
//!
//! The byte layout of every frame is documented in `protocol/SPEC.md`.
#![no_std]
