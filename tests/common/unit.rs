//! The emulated iADCS-100 in process, for command tests: a [`Unit`] owns a PicSat
//! [`Simulation`] (no in-process controller: the unit idles until commanded) and the unit's
//! command handler, and steps them as the daemon's step thread does (`Simulation::step`, then
//! `UnitHandler::after_step` and `UnitHandler::due_telemetry`). Requests go straight to
//! `UnitHandler::handle`; [`raw`] builds a request from raw payload bytes through the daemon's
//! UDP receive path (`link::udp::parse_datagram`), for payloads the typed structs cannot hold.

use std::net::SocketAddr;
use std::path::Path;

use adcs_hil::config::{self, Config};
use adcs_hil::link::udp::{parse_datagram, refusal, Datagram, Port};
use adcs_hil::link::Peer;
use adcs_hil::simulation::Simulation;
use adcs_hil::time::SimTime;
use adcs_hil::unit::handler::UnitHandler;
use adcs_hil::unit::ControllerMode;
use iadcs_protocol::unit::{Command, Op, Response, StandardTm};
use iadcs_protocol::{udp, CommandId, ErrorCode, ErrorReply, Kind};

pub const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

/// The OBC's address (a UDP peer on the loopback).
pub fn obc() -> Peer {
    Peer::Udp("127.0.0.1:40000".parse::<SocketAddr>().unwrap())
}

/// A second OBC address.
pub fn other_obc() -> Peer {
    Peer::Udp("127.0.0.1:40001".parse::<SocketAddr>().unwrap())
}

pub fn picsat() -> Config {
    config::load(Path::new(PICSAT)).unwrap().config
}

/// A telemetry push: where it went, what, and the simulation time of the step that sent it.
#[derive(Debug, Clone, Copy)]
pub struct Push {
    pub peer: Peer,
    pub resp: Response,
    pub t: SimTime,
}

pub struct Unit {
    pub config: Config,
    pub sim: Simulation,
    pub handler: UnitHandler,
    /// Every telemetry push so far.
    pub pushes: Vec<Push>,
}

/// The plant is built for this long (s): enough for every test here, short to build.
pub const SPAN_S: f64 = 120.0;

impl Unit {
    /// PicSat as configured (tumbling at the 1.78 deg/s tip-off).
    pub fn new() -> Self {
        Self::with(|_| {})
    }

    /// PicSat with `edit` applied to its configuration.
    pub fn with(edit: impl FnOnce(&mut Config)) -> Self {
        let mut c = picsat();
        edit(&mut c);
        let sim = Simulation::new(
            &c,
            Path::new(PICSAT).parent().unwrap(),
            SPAN_S,
            Some(ControllerMode::None),
        )
        .unwrap();
        let handler = UnitHandler::new(&c, &sim);
        Unit {
            config: c,
            sim,
            handler,
            pushes: Vec::new(),
        }
    }

    /// PicSat at rest (no tip-off rate) in an attitude where its star tracker sees the sky
    /// (no Sun, Earth or Moon in its exclusion cones): it acquires after its lost-in-space
    /// time.
    pub fn at_rest() -> Self {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        Self::with(|c| {
            c.attitude.tipoff_rate_degps = 0.0;
            c.attitude.q_a_i = [h, 0.0, h, 0.0];
        })
    }

    /// The attitude step, ns.
    pub fn dt_ns(&self) -> i64 {
        self.sim.plant().attitude_step_ns()
    }

    /// Simulation time now, ns.
    pub fn now_ns(&self) -> i64 {
        self.sim.time().as_ns()
    }

    /// One request from the OBC.
    pub fn send(&mut self, cmd: Command) -> Result<Response, ErrorReply> {
        self.send_from(obc(), cmd)
    }

    pub fn send_from(&mut self, peer: Peer, cmd: Command) -> Result<Response, ErrorReply> {
        self.handler.handle(&cmd, peer, &mut self.sim)
    }

    /// A request that must be acknowledged (an empty Response with its ID).
    #[track_caller]
    pub fn ack(&mut self, cmd: Command) {
        let r = self.send(cmd);
        assert_eq!(r, Ok(Response::Ack(cmd.id())), "{cmd:?}");
    }

    /// A request that must be refused with `code` and `detail`.
    #[track_caller]
    pub fn refused(&mut self, cmd: Command, code: ErrorCode, detail: u16) {
        let r = self.send(cmd);
        assert_eq!(r, Err(ErrorReply::new(code, detail)), "{cmd:?}");
    }

    /// One step as the daemon's step thread takes it.
    pub fn step(&mut self) {
        self.sim.step().expect("the plant steps");
        self.handler.after_step(&self.sim);
        let t = self.sim.time();
        let pushes = &mut self.pushes;
        self.handler
            .due_telemetry(&self.sim, |peer, resp| pushes.push(Push { peer, resp, t }));
    }

    pub fn steps(&mut self, n: usize) {
        for _ in 0..n {
            self.step();
        }
    }

    /// Steps until the simulation time is at least `t_ns`.
    pub fn run_to_ns(&mut self, t_ns: i64) {
        while self.now_ns() < t_ns {
            self.step();
        }
    }

    /// Steps for `s` seconds (rounded to whole steps).
    pub fn run_s(&mut self, s: f64) {
        let n = (s * 1e9 / self.dt_ns() as f64).round() as usize;
        self.steps(n);
    }

    /// `GetStandardTm`.
    #[track_caller]
    pub fn standard(&mut self) -> StandardTm {
        match self.send(Command::GetStandardTm) {
            Ok(Response::GetStandardTm(s)) => s,
            r => panic!("GetStandardTm: {r:?}"),
        }
    }

    /// The status register.
    #[track_caller]
    pub fn status(&mut self) -> u32 {
        self.standard().status
    }

    /// The unit clock now, ms (`GetDateTime`).
    #[track_caller]
    pub fn clock_ms(&mut self) -> u64 {
        match self.send(Command::GetDateTime) {
            Ok(Response::GetDateTime(d)) => u64::from(d.seconds) * 1000 + u64::from(d.millis),
            r => panic!("GetDateTime: {r:?}"),
        }
    }

    /// The unit clock's reading at simulation time `t_ns` (from the clock now).
    pub fn clock_ms_at(&mut self, t_ns: i64) -> u64 {
        let now = self.now_ns();
        let ms = self.clock_ms() as i64;
        (ms + (t_ns - now).div_euclid(1_000_000)) as u64
    }

    /// Pushes of telemetry `op` so far.
    pub fn pushes_of(&self, op: Op) -> Vec<Push> {
        self.pushes
            .iter()
            .filter(|p| p.resp.id() == op.id())
            .copied()
            .collect()
    }
}

impl Default for Unit {
    fn default() -> Self {
        Self::new()
    }
}

/// Reads a telemetry value: `get!(unit, GetSensorTm)` is the `SensorTm` of a successful
/// `GetSensorTm` (panics on any other reply).
#[macro_export]
macro_rules! get {
    ($u:expr, $v:ident) => {
        match $u.send(iadcs_protocol::unit::Command::$v) {
            Ok(iadcs_protocol::unit::Response::$v(x)) => x,
            r => panic!("{}: {:?}", stringify!($v), r),
        }
    };
}

/// A request with raw payload bytes as the daemon receives it: a well-framed UDP datagram
/// through `parse_datagram`; the command if it decodes, else the error reply the daemon
/// sends (`refusal`).
pub fn raw(id: CommandId, payload: &[u8]) -> Result<Command, ErrorReply> {
    let repr = udp::Repr {
        kind: Kind::Request,
        sim: false,
        seq: 1,
        sim_time_ns: 0,
        id,
    };
    let mut buf = [0u8; udp::MAX_FRAME];
    let n = repr.emit(payload, &mut buf).expect("a frame");
    match parse_datagram(Port::Unit, &buf[..n]) {
        Datagram::Unit { cmd, .. } => Ok(cmd),
        Datagram::Undecodable { error, .. } => Err(refusal(&error)),
        d => panic!("{id:?}: not a request the daemon answers: {d:?}"),
    }
}

/// The payload bytes of a typed request.
pub fn payload(cmd: &Command) -> Vec<u8> {
    let mut buf = [0u8; iadcs_protocol::MAX_PAYLOAD];
    let n = cmd.encode_payload(&mut buf).expect("encodes");
    buf[..n].to_vec()
}

/// `cmd`'s payload with the big-endian f32 at `offset` replaced by `x` (e.g. NaN), as the
/// daemon decodes it.
pub fn with_f32(cmd: &Command, offset: usize, x: f32) -> Result<Command, ErrorReply> {
    let mut p = payload(cmd);
    p[offset..offset + 4].copy_from_slice(&x.to_be_bytes());
    raw(cmd.id(), &p)
}

/// `cmd`'s payload with the byte at `offset` replaced by `b`, as the daemon decodes it.
pub fn with_byte(cmd: &Command, offset: usize, b: u8) -> Result<Command, ErrorReply> {
    let mut p = payload(cmd);
    p[offset] = b;
    raw(cmd.id(), &p)
}

pub fn oor(offset: u16) -> ErrorReply {
    ErrorReply::new(ErrorCode::OutOfRange, offset)
}
