//! Devices: gyro, magnetometer, star tracker, magnetorquers, reaction wheels, faults.
//! Truth in, what the hardware would report out (and commands in, what actuators would do out).
