//! `adcs-fsw`: reference flight software for the iADCS-100 emulated by `adcs-hil`.
//!
//! It depends on `iadcs-protocol` only: proof that the wire specification is enough to fly
//! against the unit. Controllers (B-dot detumble, target pointing) and estimation land here.
#![cfg_attr(not(test), no_std)]

pub mod bdot;
