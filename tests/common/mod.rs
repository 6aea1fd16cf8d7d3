#![allow(dead_code)]
pub mod allan;
