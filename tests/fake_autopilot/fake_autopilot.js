#!/usr/bin/env node
'use strict';
// Fake PX4 / ArduPilot-Copter autopilot speaking MAVLink v2 over UDP or TCP, for integration tests
// of swarmsweep's MAVLink backend. See README.md.

const crypto = require('crypto');
const dgram = require('dgram');
const dns = require('dns');
const fs = require('fs');
const net = require('net');
const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common, ardupilotmega,
} = require('node-mavlink');

const USAGE = `usage: node fake_autopilot.js --profile px4|ardupilot
       (--connect HOST:PORT | --listen PORT | --tcp-listen PORT)
       [--rate-hz 20] [--ready-after-s 5|8] [--prearm-fail TEXT] [--stop-streams-after-s S]
       [--log FILE] [--silent-after-s S] [--takeover-after-s S] [--deny-arm N]
       [--offboard-loss-s 0.5] [--sysid 1] [--compid 1] [--signing-key PASSPHRASE_OR_HEX]
       [--refuse-land unsupported|denied|unanswered] [--refuse-land-mode unsupported|denied|unanswered]

  --connect HOST:PORT  bind an ephemeral UDP port on 127.0.0.1, send everything to HOST:PORT
  --listen PORT        bind UDP 127.0.0.1:PORT, answer the last sender
  --tcp-listen PORT    TCP server on 127.0.0.1:PORT (like ArduPilot SITL's tcp:5760): one client
                       at a time, a new client replaces the old one; the vehicle's clock
                       (readiness, physics) starts when the first client connects
  --rate-hz R          default stream rate, used when SET_MESSAGE_INTERVAL asks for interval 0
                       (default 20). Only HEARTBEAT (1 Hz) is sent unasked; SYS_STATUS, ATTITUDE,
                       LOCAL_POSITION_NED, DISTANCE_SENSOR, EXTENDED_SYS_STATE and ALTITUDE (px4) /
                       EKF_STATUS_REPORT (ardupilot) are sent only once asked by
                       MAV_CMD_SET_MESSAGE_INTERVAL (511), each at its own interval
  --ready-after-s S    pre-arm checks and position estimate ready S s after the vehicle starts
                       (default 5 for px4, 8 for ardupilot; 0 = at once). Before that, arming and
                       OFFBOARD / GUIDED are refused. ardupilot: SYS_STATUS pre-arm bit healthy
                       at 0.55 * S, position (arming, GUIDED) at S
  --prearm-fail TEXT   the pre-arm checks never pass; arming is refused with STATUSTEXT TEXT
                       (px4) / "PreArm: TEXT" (ardupilot, also repeated every 30 s)
  --stop-streams-after-s S  S s after the first arming, forget every stream interval (as if the
                       autopilot reset them): telemetry stops until asked again
  --log FILE           JSON-lines log (default: stdout)
  --silent-after-s S   S s after first arming, stop sending anything (keeps simulating and logging)
  --takeover-after-s S S s after entering OFFBOARD (px4) / GUIDED above 0.5 m (ardupilot),
                       switch to POSCTL / LOITER as a pilot would and ignore further setpoints
  --deny-arm N         refuse the first N arm requests once ready with TEMPORARILY_REJECTED (1)
  --offboard-loss-s T  px4: leave OFFBOARD for POSCTL when no setpoint for T s (default 0.5)
  --sysid N --compid N our MAVLink system / component id (default 1 / 1)
  --refuse-land R      answer NAV_LAND with UNSUPPORTED (3) or DENIED (2), or not at all; no landing
  --refuse-land-mode R the same for DO_SET_MODE / SET_MODE asking for the land mode (px4 AUTO.LAND,
                       ardupilot LAND)
  --signing-key K      MAVLink 2 signing: key = the 32 bytes of K if K is exactly 64 hex digits,
                       else SHA-256(K as UTF-8). Everything sent is signed (link id 0); incoming
                       frames without a valid signature (or with a replayed timestamp) are dropped
  --help               this text`;

// ---------------------------------------------------------------- options
function usageError(msg) {
  process.stderr.write(`fake_autopilot: ${msg} (try --help)\n`);
  process.exit(2);
}

// Same rule as the C++ side (swarmsweep::mavlink::key_from_text): exactly 64 hex digits are the
// key itself, anything else is hashed.
function keyFromText(text) {
  if (/^[0-9a-fA-F]{64}$/.test(text)) return Buffer.from(text, 'hex');
  return crypto.createHash('sha256').update(Buffer.from(text, 'utf8')).digest();
}

function parseArgs(argv) {
  const spec = {
    '--profile': 'str', '--connect': 'str', '--listen': 'int', '--tcp-listen': 'int', '--rate-hz': 'num',
    '--log': 'str', '--silent-after-s': 'num', '--takeover-after-s': 'num', '--deny-arm': 'int',
    '--offboard-loss-s': 'num', '--sysid': 'int', '--compid': 'int', '--signing-key': 'str',
    '--ready-after-s': 'num', '--prearm-fail': 'str', '--stop-streams-after-s': 'num',
    '--refuse-land': 'str', '--refuse-land-mode': 'str',
  };
  const o = {};
  for (let i = 0; i < argv.length; i++) {
    let a = argv[i];
    let v;
    if (a === '--help' || a === '-h') { process.stdout.write(USAGE + '\n'); process.exit(0); }
    const eq = a.indexOf('=');
    if (a.startsWith('--') && eq > 0) { v = a.slice(eq + 1); a = a.slice(0, eq); }
    const kind = spec[a];
    if (!kind) usageError(`unknown option '${a}'`);
    if (v === undefined) {
      if (i + 1 >= argv.length) usageError(`option ${a} needs a value`);
      v = argv[++i];
    }
    if (kind === 'str') {
      if (v === '') usageError(`option ${a} needs a non-empty value`);
      o[a] = v;
    } else {
      const n = Number(v);
      if (v.trim() === '' || !Number.isFinite(n)) usageError(`option ${a}: '${v}' is not a number`);
      if (kind === 'int' && !Number.isInteger(n)) usageError(`option ${a}: '${v}' is not an integer`);
      o[a] = n;
    }
  }
  const cfg = {
    profile: o['--profile'],
    rateHz: o['--rate-hz'] ?? 20,
    logFile: o['--log'] ?? null,
    silentAfter: o['--silent-after-s'] ?? null,
    takeoverAfter: o['--takeover-after-s'] ?? null,
    denyArm: o['--deny-arm'] ?? 0,
    offboardLoss: o['--offboard-loss-s'] ?? 0.5,
    sysid: o['--sysid'] ?? 1,
    compid: o['--compid'] ?? 1,
    signingKey: o['--signing-key'] === undefined ? null : keyFromText(o['--signing-key']),
    readyAfter: o['--ready-after-s'] ?? null,  // default per profile, below
    prearmFail: o['--prearm-fail'] ?? null,
    stopStreamsAfter: o['--stop-streams-after-s'] ?? null,
    refuseLand: o['--refuse-land'] ?? null,
    refuseLandMode: o['--refuse-land-mode'] ?? null,
    connect: null,
    listen: null,
    tcpListen: null,
  };
  if (cfg.profile === undefined) usageError('missing --profile px4|ardupilot');
  if (cfg.profile !== 'px4' && cfg.profile !== 'ardupilot') usageError(`bad --profile '${cfg.profile}' (px4|ardupilot)`);
  const links = ['--connect', '--listen', '--tcp-listen'].filter(k => o[k] !== undefined);
  if (links.length !== 1) usageError('give exactly one of --connect HOST:PORT, --listen PORT and --tcp-listen PORT');
  if (o['--connect'] !== undefined) {
    const m = /^(.+):(\d+)$/.exec(o['--connect']);
    if (!m || +m[2] < 1 || +m[2] > 65535) usageError(`bad --connect '${o['--connect']}' (HOST:PORT)`);
    cfg.connect = { host: m[1].replace(/^\[(.*)\]$/, '$1'), port: +m[2] };
  } else if (o['--listen'] !== undefined) {
    if (o['--listen'] < 1 || o['--listen'] > 65535) usageError(`bad --listen port ${o['--listen']}`);
    cfg.listen = o['--listen'];
  } else {
    if (o['--tcp-listen'] < 1 || o['--tcp-listen'] > 65535) usageError(`bad --tcp-listen port ${o['--tcp-listen']}`);
    cfg.tcpListen = o['--tcp-listen'];
  }
  if (cfg.readyAfter === null) cfg.readyAfter = cfg.profile === 'px4' ? 5 : 8;
  if (!(cfg.rateHz > 0 && cfg.rateHz <= 1000)) usageError('--rate-hz must be in (0, 1000]');
  if (cfg.readyAfter < 0) usageError('--ready-after-s must be >= 0');
  if (cfg.stopStreamsAfter !== null && cfg.stopStreamsAfter < 0) usageError('--stop-streams-after-s must be >= 0');
  if (cfg.silentAfter !== null && cfg.silentAfter < 0) usageError('--silent-after-s must be >= 0');
  if (cfg.takeoverAfter !== null && cfg.takeoverAfter < 0) usageError('--takeover-after-s must be >= 0');
  if (cfg.denyArm < 0) usageError('--deny-arm must be >= 0');
  for (const k of ['refuseLand', 'refuseLandMode']) {
    if (cfg[k] !== null && !['unsupported', 'denied', 'unanswered'].includes(cfg[k])) {
      usageError(`bad --${k === 'refuseLand' ? 'refuse-land' : 'refuse-land-mode'} '${cfg[k]}' (unsupported|denied|unanswered)`);
    }
  }
  if (!(cfg.offboardLoss > 0)) usageError('--offboard-loss-s must be > 0');
  if (cfg.sysid < 1 || cfg.sysid > 255) usageError('--sysid must be in 1..255');
  if (cfg.compid < 1 || cfg.compid > 255) usageError('--compid must be in 1..255');
  return cfg;
}

const cfg = parseArgs(process.argv.slice(2));
const PX4 = cfg.profile === 'px4';

// ---------------------------------------------------------------- constants
const CMD = { NAV_LAND: 21, NAV_TAKEOFF: 22, DO_SET_MODE: 176, ARM_DISARM: 400, SET_MESSAGE_INTERVAL: 511 };
const RES = { ACCEPTED: 0, TEMPORARILY_REJECTED: 1, DENIED: 2, UNSUPPORTED: 3, FAILED: 4 };
const SEV = { CRITICAL: 2, WARNING: 4, INFO: 6 };
const FORCE_MAGIC = 21196; // COMPONENT_ARM_DISARM param2: force (skip checks)
const PX4_MAIN = { 1: 'MANUAL', 2: 'ALTCTL', 3: 'POSCTL', 4: 'AUTO', 5: 'ACRO', 6: 'OFFBOARD', 7: 'STABILIZED', 8: 'RATTITUDE' };
const PX4_AUTO_SUB = { 1: 'READY', 2: 'TAKEOFF', 3: 'LOITER', 4: 'MISSION', 5: 'RTL', 6: 'LAND' };
const PX4_POSCTL = 3, PX4_AUTO = 4, PX4_OFFBOARD = 6, PX4_SUB_LAND = 6;
const APM_MODES = {
  0: 'STABILIZE', 1: 'ACRO', 2: 'ALT_HOLD', 3: 'AUTO', 4: 'GUIDED', 5: 'LOITER', 6: 'RTL', 7: 'CIRCLE',
  9: 'LAND', 11: 'DRIFT', 13: 'SPORT', 15: 'AUTOTUNE', 16: 'POSHOLD', 17: 'BRAKE', 18: 'THROW', 21: 'SMART_RTL',
};
// Copter modes whose requires_GPS() is true: refused before the position estimate is ready
const APM_NEEDS_POSITION = new Set([3, 4, 5, 6, 7, 11, 16, 17, 21]);
const APM_GUIDED = 4, APM_LOITER = 5, APM_LAND = 9, APM_STABILIZE = 0;
const MAX_H = 5, MAX_V = 2, MAX_YAW_RATE = 2;
const LAND_SPEED = 0.5, APM_TAKEOFF_SPEED = 1.0, APM_SETPOINT_TIMEOUT = 3.0;
const PHYSICS_HZ = 100;
const APM_PREARM_FRACTION = 0.55;   // ardupilot: pre-arm bit healthy at 0.55 * ready-after-s
const APM_PREARM_REPEAT_S = 30;     // ardupilot: failing pre-arm checks reported every 30 s
const PX4_MODE_REJECT_TEXT_S = 1;   // px4: "Switching to ... not available" at most once a second
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

// SYS_STATUS onboard_control_sensors_* bits (MAV_SYS_STATUS_SENSOR)
const SENSOR = {
  GYRO: 0x1, ACCEL: 0x2, MAG: 0x4, BARO: 0x8, GPS: 0x20, RATE_CTRL: 0x400, ATT_CTRL: 0x800,
  YAW_POS: 0x1000, Z_CTRL: 0x2000, XY_CTRL: 0x4000, MOTORS: 0x8000, AHRS: 0x200000,
  BATTERY: 0x2000000, PREARM_CHECK: 0x10000000,
};
const SENSORS_BASE = (SENSOR.GYRO | SENSOR.ACCEL | SENSOR.MAG | SENSOR.BARO | SENSOR.GPS | SENSOR.RATE_CTRL
  | SENSOR.ATT_CTRL | SENSOR.YAW_POS | SENSOR.Z_CTRL | SENSOR.XY_CTRL | SENSOR.MOTORS | SENSOR.AHRS
  | SENSOR.BATTERY) >>> 0;
// EKF_STATUS_REPORT flags (EKF_STATUS_FLAGS)
const EKF = {
  ATTITUDE: 0x1, VEL_HORIZ: 0x2, VEL_VERT: 0x4, POS_HORIZ_REL: 0x8, POS_HORIZ_ABS: 0x10, POS_VERT_ABS: 0x20,
  CONST_POS_MODE: 0x80, PRED_POS_HORIZ_REL: 0x100, PRED_POS_HORIZ_ABS: 0x200,
};
const EKF_FLAGS_STARTING = EKF.ATTITUDE | EKF.VEL_HORIZ | EKF.VEL_VERT;                     // 0x007
const EKF_FLAGS_READY = EKF_FLAGS_STARTING | EKF.POS_HORIZ_REL | EKF.POS_HORIZ_ABS | EKF.POS_VERT_ABS
  | EKF.PRED_POS_HORIZ_REL | EKF.PRED_POS_HORIZ_ABS;                                         // 0x33F

// ---------------------------------------------------------------- log
const T0 = process.hrtime.bigint();
const now = () => Number(process.hrtime.bigint() - T0) / 1e9;
let logFd = null;
if (cfg.logFile) {
  try { logFd = fs.openSync(cfg.logFile, 'w'); } catch (e) {
    process.stderr.write(`fake_autopilot: cannot open log '${cfg.logFile}': ${e.message}\n`);
    process.exit(2);
  }
}
function writeLine(obj) {
  const line = JSON.stringify(obj) + '\n';
  try {
    if (logFd !== null) fs.writeSync(logFd, line);
    else process.stdout.write(line); // synchronous for files, pipes and TTYs on Linux
  } catch (_) { /* log sink gone: keep simulating */ }
}
const r = (v, d = 3) => Math.round(v * 10 ** d) / 10 ** d;
function event(name, details = {}) { writeLine({ t: r(now()), kind: 'event', event: name, ...details }); }

// ---------------------------------------------------------------- state
const st = {
  // PX4: mode = {main, sub}; ArduPilot: mode = number
  mode: PX4 ? { main: PX4_POSCTL, sub: 0 } : APM_STABILIZE,
  armed: false,
  x: 0, y: 0, z: 0, yaw: 0,
  vx: 0, vy: 0, vz: 0, yawRate: 0,          // actual (NED), what telemetry reports
  cmd: { vx: 0, vy: 0, vz: 0, yawRate: 0 }, // last commanded velocity (NED, clamped)
  setpoints: 0,
  heartbeatMode: null,                      // the custom mode of the last heartbeat sent
  setpointTimes: [],                        // arrival times within the last second
  lastSetpoint: -Infinity,
  apmSetpointStale: false,
  offboardSince: null,                      // PX4 takeover timer
  guidedHighSince: null,                    // ArduPilot takeover timer
  pilotOverride: false,                     // after --takeover-after-s fired
  denyArmLeft: cfg.denyArm,
  firstArmedAt: null,
  silent: false,
  takeoffTarget: null,                      // ArduPilot NAV_TAKEOFF in progress
  airborne: false,                          // ArduPilot: took off, guided velocity allowed
  vehicleT0: null,                          // now() when the vehicle's clock started
  prearmOk: false,                          // pre-arm checks pass (SYS_STATUS bit 28 healthy)
  ready: false,                             // position estimate ready: arming / OFFBOARD / GUIDED allowed
  heard: false,                             // a valid frame came from a client
  streamsStopped: false,                    // --stop-streams-after-s fired
  lastPrearmReport: null,                   // ardupilot --prearm-fail: last "PreArm: ..." time
  lastModeRejectText: -Infinity,            // px4: rate limit of "Switching to ... not available"
  bootTextsSent: false,                     // ardupilot: "ArduPilot Ready"
  yawAligned: false,                        // ardupilot: "EKF3 IMU0 MAG0 initial yaw alignment complete"
};
const alt = () => -st.z;
const vehicleTime = () => (st.vehicleT0 === null ? -Infinity : now() - st.vehicleT0);

function modeName(m = st.mode) {
  if (!PX4) return APM_MODES[m] ?? `MODE_${m}`;
  if (m.main === PX4_AUTO) return m.sub === PX4_SUB_LAND ? 'LAND' : `AUTO_${PX4_AUTO_SUB[m.sub] ?? m.sub}`;
  return PX4_MAIN[m.main] ?? `MAIN_${m.main}`;
}
const customMode = () => (PX4 ? ((st.mode.main << 16) | (st.mode.sub << 24)) >>> 0 : st.mode);
const isOffboard = () => PX4 && st.mode.main === PX4_OFFBOARD;
const isGuided = () => !PX4 && st.mode === APM_GUIDED;
const isLand = () => (PX4 ? st.mode.main === PX4_AUTO && st.mode.sub === PX4_SUB_LAND : st.mode === APM_LAND);

function setMode(newMode, reason) {
  const from = modeName();
  const changed = PX4 ? (newMode.main !== st.mode.main || newMode.sub !== st.mode.sub) : newMode !== st.mode;
  st.mode = newMode;
  if (!changed) return;
  const t = now();
  st.offboardSince = isOffboard() ? t : null;
  if (!isGuided()) { st.guidedHighSince = null; st.takeoffTarget = null; }
  st.cmd = { vx: 0, vy: 0, vz: 0, yawRate: 0 };
  event('mode', { from, to: modeName(), custom_mode: customMode(), reason });
}

function setArmed(armed, reason) {
  if (armed === st.armed) return;
  st.armed = armed;
  if (armed) {
    if (st.firstArmedAt === null) st.firstArmedAt = now();
    event('armed', { reason });
  } else {
    st.takeoffTarget = null;
    st.airborne = false;
    event('disarmed', { reason });
  }
}

// ---------------------------------------------------------------- signing (MAVLink 2)
// Trailer of a signed frame (13 bytes after the CRC): link id (1), timestamp (6, little endian,
// 10 us units since 2015-01-01 00:00 UTC), signature (6) = the first 6 bytes of
// SHA-256(key + frame from the 0xFD magic byte through the CRC + link id + timestamp).
// Built here with node's crypto rather than node-mavlink's sign(), whose timestamp has
// millisecond resolution (two frames in one millisecond would share a timestamp).
const IFLAG_SIGNED = 0x01, SIGNATURE_LEN = 13, LINK_ID = 0;
const EPOCH_2015_MS = Date.UTC(2015, 0, 1);
const WALL0_MS = Date.now(), HR0 = process.hrtime.bigint();
const signingTimeNow = () => Math.floor((WALL0_MS - EPOCH_2015_MS) * 100 + Number(process.hrtime.bigint() - HR0) / 1e4);
const signatureOf = (key, signedPart) => crypto.createHash('sha256').update(key).update(signedPart).digest().subarray(0, 6);

let lastTxStamp = 0;
function signFrame(frame) { // frame: a v2 frame whose incompat flags already hold IFLAG_SIGNED (the CRC covers them)
  lastTxStamp = Math.max(signingTimeNow(), lastTxStamp + 1); // strictly increasing
  const b = Buffer.alloc(frame.length + SIGNATURE_LEN);
  frame.copy(b, 0);
  b[frame.length] = LINK_ID;
  b.writeUIntLE(lastTxStamp, frame.length + 1, 6);
  signatureOf(cfg.signingKey, b.subarray(0, frame.length + 7)).copy(b, frame.length + 7);
  return b;
}

const rxStamps = new Map(); // "sysid/compid/link" -> last accepted timestamp
function verifyFrame(b) {
  if (b.length < 12 || b[0] !== MavLinkProtocolV2.START_BYTE || !(b[2] & IFLAG_SIGNED)) return false;
  if (b.length !== MavLinkProtocolV2.PAYLOAD_OFFSET + b[1] + 2 + SIGNATURE_LEN) return false;
  const sigAt = b.length - 6;
  if (!crypto.timingSafeEqual(signatureOf(cfg.signingKey, b.subarray(0, sigAt)), b.subarray(sigAt))) return false;
  const stream = `${b[5]}/${b[6]}/${b[sigAt - 7]}`;
  const ts = b.readUIntLE(sigAt - 6, 6);
  const last = rxStamps.get(stream);
  if (last !== undefined && ts <= last) return false; // replay or out of order
  rxStamps.set(stream, ts);
  return true;
}

const badSig = { count: 0, logged: 0, lastEventAt: -Infinity };
function logBadSignatures() { // at most one event per second, and only when the count moved
  const t = now();
  if (badSig.count === badSig.logged || t - badSig.lastEventAt < 1.0) return;
  badSig.lastEventAt = t;
  badSig.logged = badSig.count;
  event('bad_signature', { count: badSig.count });
}

// ---------------------------------------------------------------- transport
// UDP (--connect, --listen): peer = {address, port}. TCP (--tcp-listen): tcpClient = the one socket.
let peer = null;
let tcpClient = null;
const sock = cfg.tcpListen === null ? dgram.createSocket('udp4') : null;
const linkUp = () => (cfg.tcpListen !== null ? tcpClient !== null : peer !== null);
const proto = new MavLinkProtocolV2(cfg.sysid, cfg.compid, cfg.signingKey ? IFLAG_SIGNED : 0);
let txSeq = 0;
function tx(msg) {
  let b;
  try { b = proto.serialize(msg, txSeq); } catch (_) { return; }
  txSeq = (txSeq + 1) & 255;
  if (cfg.signingKey) b = signFrame(b);
  if (st.silent) return;
  if (cfg.tcpListen !== null) {
    if (tcpClient && !tcpClient.destroyed) tcpClient.write(b);
  } else if (peer) sock.send(b, peer.port, peer.address, () => {});
}

function sendHeartbeat() {
  const hb = new minimal.Heartbeat();
  hb.type = 2;                       // MAV_TYPE_QUADROTOR
  hb.autopilot = PX4 ? 12 : 3;       // MAV_AUTOPILOT_PX4 / ARDUPILOTMEGA
  hb.baseMode = 1 | (st.armed ? 0x80 : 0);
  hb.customMode = customMode();
  hb.systemStatus = st.armed ? 4 : 3; // ACTIVE / STANDBY
  hb.mavlinkVersion = 3;
  tx(hb);
  // The first heartbeat that shows a new mode: what a client learns the mode from.
  if (linkUp() && !st.silent && hb.customMode !== st.heartbeatMode) {
    st.heartbeatMode = hb.customMode;
    event('heartbeat_mode', { to: modeName(), setpoints: st.setpoints });
  }
}

// ---------------------------------------------------------------- STATUSTEXT
// Texts produced while a command is handled are sent after its COMMAND_ACK (as the real ones do).
// ardupilot sends STATUSTEXT only once it has heard a client; earlier texts are dropped (logged
// with sent: false). Longer than 50 characters: chunks with a common id and chunk_seq 0, 1, ...
let deferredTexts = null;
let statusTextId = 0;
function statustext(severity, text) {
  if (deferredTexts) { deferredTexts.push([severity, text]); return; }
  const sent = linkUp() && !st.silent && (PX4 || st.heard);
  event('statustext', { severity, text, sent });
  if (!sent) return;
  const ascii = text.replace(/[^\x20-\x7e]/g, '?');
  const chunks = [];
  if (ascii.length <= 50) chunks.push(ascii);
  else {
    for (let i = 0; i < ascii.length; i += 50) chunks.push(ascii.slice(i, i + 50));
    if (chunks[chunks.length - 1].length === 50) chunks.push(''); // the last chunk must hold a NUL
  }
  const id = chunks.length > 1 ? (statusTextId = (statusTextId % 65535) + 1) : 0;
  chunks.forEach((c, i) => {
    const m = new common.StatusText();
    m.severity = severity; m.text = c; m.id = id; m.chunkSeq = chunks.length > 1 ? i : 0;
    tx(m);
  });
}

// ---------------------------------------------------------------- telemetry
function landedState() {
  const a = alt();
  if (a <= 1e-3 && !(st.vz < 0)) return 1;              // ON_GROUND
  if (!PX4 && st.takeoffTarget !== null) return 3;      // TAKEOFF
  if (PX4 && st.armed && st.vz < 0 && a < 0.5) return 3;
  if (isLand() || (!st.armed && a > 0)) return 4;       // LANDING
  return 2;                                             // IN_AIR
}
const bootMs = () => Math.floor(Math.max(0, vehicleTime()) * 1000) >>> 0;

function sendSysStatus() {
  const s = new common.SysStatus();
  const prearmPresent = PX4 ? 0 : SENSOR.PREARM_CHECK; // the real PX4 sets bit 28 in health only
  s.onboardControlSensorsPresent = (SENSORS_BASE | prearmPresent) >>> 0;
  s.onboardControlSensorsEnabled = (SENSORS_BASE | prearmPresent) >>> 0;
  s.onboardControlSensorsHealth = (SENSORS_BASE | (st.prearmOk ? SENSOR.PREARM_CHECK : 0)) >>> 0;
  s.load = 250;                      // 25 %
  s.voltageBattery = 16200;          // mV
  s.currentBattery = st.armed ? 1200 : 50; // cA
  s.batteryRemaining = 95;
  s.dropRateComm = 0; s.errorsComm = 0;
  s.errorsCount1 = 0; s.errorsCount2 = 0; s.errorsCount3 = 0; s.errorsCount4 = 0;
  s.onboardControlSensorsPresentExtended = 0; s.onboardControlSensorsEnabledExtended = 0;
  s.onboardControlSensorsHealthExtended = 0;
  tx(s);
}

function sendAttitude() {
  const att = new common.Attitude();
  att.timeBootMs = bootMs(); att.roll = 0; att.pitch = 0; att.yaw = st.yaw;
  att.rollspeed = 0; att.pitchspeed = 0; att.yawspeed = st.yawRate;
  tx(att);
}

function sendLocalPosition() {
  if (!PX4 && !st.ready) return; // ArduPilot has no local position before the EKF origin is set
  const lp = new common.LocalPositionNed();
  lp.timeBootMs = bootMs(); lp.x = st.x; lp.y = st.y; lp.z = st.z; lp.vx = st.vx; lp.vy = st.vy; lp.vz = st.vz;
  tx(lp);
}

function sendDistanceSensor() {
  const ds = new common.DistanceSensor();
  ds.timeBootMs = bootMs(); ds.minDistance = 10; ds.maxDistance = 4000;
  ds.currentDistance = Math.min(65535, Math.max(0, Math.round(alt() * 100)));
  ds.type = 0; ds.id = 0; ds.orientation = 25; ds.covariance = 0;
  tx(ds);
}

function sendAltitude() {
  const a = alt();
  const al = new common.Altitude();
  al.timeUsec = BigInt(Math.floor(Math.max(0, vehicleTime()) * 1e6));
  al.altitudeMonotonic = a; al.altitudeAmsl = a; al.altitudeLocal = a; al.altitudeRelative = a;
  al.altitudeTerrain = 0; al.bottomClearance = a;
  tx(al);
}

function sendExtendedSysState() {
  const es = new common.ExtendedSysState();
  es.vtolState = 0; es.landedState = landedState();
  tx(es);
}

function sendEkfStatusReport() {
  const e = new ardupilotmega.EkfStatusReport();
  e.flags = st.ready ? EKF_FLAGS_READY : EKF_FLAGS_STARTING; // never CONST_POS_MODE once ready
  e.velocityVariance = st.ready ? 0.02 : 0.5;
  e.posHorizVariance = st.ready ? 0.01 : 0.8;
  e.posVertVariance = st.ready ? 0.01 : 0.3;
  e.compassVariance = st.ready ? 0.01 : 0.2;
  e.terrainAltVariance = 0;
  e.airspeedVariance = 0;
  tx(e);
}

// ---------------------------------------------------------------- streams (SET_MESSAGE_INTERVAL)
// Nothing but HEARTBEAT is sent until a client asks for a message id; each stream then has its own
// interval, kept by a self-correcting timer (its average rate does not drift).
const STREAMABLE = {
  1: sendSysStatus, 30: sendAttitude, 32: sendLocalPosition, 132: sendDistanceSensor, 245: sendExtendedSysState,
  ...(PX4 ? { 141: sendAltitude } : { 193: sendEkfStatusReport }),
};
const streams = new Map(); // msgid -> {intervalMs, next, timer}
const wallMs = () => now() * 1000;

function stopStream(msgid) {
  const s = streams.get(msgid);
  if (!s) return;
  clearTimeout(s.timer);
  streams.delete(msgid);
}

function startStream(msgid, intervalUs) {
  const intervalMs = Math.min(2 ** 31 - 1, Math.max(1, intervalUs / 1000));
  const old = streams.get(msgid);
  if (old && old.intervalMs === intervalMs) return; // asked again at the same rate: keep the phase
  stopStream(msgid);
  const s = { intervalMs, next: wallMs(), timer: null };
  streams.set(msgid, s);
  const fire = () => {
    if (streams.get(msgid) !== s) return;
    if (linkUp()) { try { STREAMABLE[msgid](); } catch (e) { process.stderr.write(`fake_autopilot: stream ${msgid}: ${e && e.message}\n`); } }
    const t = wallMs();
    s.next += s.intervalMs;
    if (s.next < t - s.intervalMs) s.next = t + s.intervalMs; // fell far behind (e.g. paused): resync
    s.timer = setTimeout(fire, Math.max(0, s.next - t));
  };
  s.timer = setTimeout(fire, 0); // the first one right after the COMMAND_ACK
}

function streamRequest(p1, p2) {
  const msgid = Number.isFinite(p1) ? Math.trunc(p1) : -1;
  let res, reason = null, effective = null;
  if (!STREAMABLE[msgid] || msgid !== p1) {
    res = RES.DENIED; reason = 'not_streamable';
    if (!PX4) statustext(SEV.INFO, `No ap_message for mavlink id (${msgid < 0 ? 0 : msgid >>> 0})`);
  } else if (p2 === -1) {
    stopStream(msgid); res = RES.ACCEPTED; effective = -1;
  } else if (p2 === 0 || p2 > 0) {
    effective = p2 === 0 ? Math.round(1e6 / cfg.rateHz) : p2;
    startStream(msgid, effective); res = RES.ACCEPTED;
  } else {
    res = RES.DENIED; reason = 'bad_interval';
  }
  event('stream', { msgid, interval_us: p2, result: res, ...(effective !== null ? { effective_us: effective } : {}) });
  return [res, reason];
}

// ---------------------------------------------------------------- readiness
// px4: pre-arm checks and position estimate both pass at --ready-after-s S. ardupilot: the pre-arm
// bit is healthy at 0.55 * S, the position estimate (arming, GUIDED, EKF position flags) at S.
// --prearm-fail: the pre-arm checks never pass; the position estimate still becomes ready.
function updateReadiness() {
  const vt = vehicleTime();
  if (vt === -Infinity) return;
  const S = cfg.readyAfter;
  const apmPrearmAt = APM_PREARM_FRACTION * S;
  if (!PX4 && !st.bootTextsSent && vt >= Math.min(1, apmPrearmAt)) {
    st.bootTextsSent = true;
    statustext(SEV.INFO, 'ArduPilot Ready');
  }
  if (!PX4 && !st.yawAligned && vt >= apmPrearmAt) {
    st.yawAligned = true;
    statustext(SEV.INFO, 'EKF3 IMU0 MAG0 initial yaw alignment complete');
  }
  if (!st.prearmOk && cfg.prearmFail === null && vt >= (PX4 ? S : apmPrearmAt)) {
    st.prearmOk = true;
    event('ready', { what: 'prearm' });
  }
  if (!st.ready && vt >= S) {
    st.ready = true;
    event('ready', { what: 'position' });
    if (PX4) { if (st.prearmOk) statustext(SEV.INFO, 'Ready for takeoff!'); } else {
      statustext(SEV.INFO, 'EKF3 IMU0 origin set');
      statustext(SEV.INFO, 'EKF3 IMU0 is using GPS');
    }
  }
  if (!PX4 && cfg.prearmFail !== null && !st.armed && vt >= apmPrearmAt
      && (st.lastPrearmReport === null || vt - st.lastPrearmReport >= APM_PREARM_REPEAT_S)) {
    st.lastPrearmReport = vt;
    statustext(SEV.CRITICAL, `PreArm: ${cfg.prearmFail}`);
  }
}

// ---------------------------------------------------------------- commands
// Each handler returns [result, reason]; reason (for the `refused` event) only when not accepted.
function armRequest(force) {
  if (st.armed) return [RES.ACCEPTED];
  if (!force) { // param2 = 21196 skips the checks, as on the real ones
    if (cfg.prearmFail !== null) {
      if (PX4) statustext(SEV.WARNING, cfg.prearmFail); else statustext(SEV.CRITICAL, `PreArm: ${cfg.prearmFail}`);
      return [PX4 ? RES.TEMPORARILY_REJECTED : RES.FAILED, 'prearm_fail'];
    }
    if (!st.ready) {
      if (PX4) statustext(SEV.WARNING, 'Arming denied: Resolve system health failures first');
      else statustext(SEV.CRITICAL, 'Arm: Need Position Estimate');
      return [PX4 ? RES.TEMPORARILY_REJECTED : RES.FAILED, 'not_ready'];
    }
  }
  if (st.denyArmLeft > 0) { st.denyArmLeft--; return [RES.TEMPORARILY_REJECTED, 'deny_arm']; }
  if (!PX4 && !isGuided()) return [RES.DENIED, 'mode_not_armable'];
  setArmed(true, force ? 'forced' : 'command');
  return [RES.ACCEPTED];
}

function disarmRequest(force) {
  if (!st.armed) return [RES.ACCEPTED];
  const onGround = landedState() === 1;
  if (!onGround && !force) {
    if (PX4) statustext(SEV.CRITICAL, 'Disarming denied: not landed');
    return [RES.FAILED, 'in_air'];
  }
  setArmed(false, onGround ? 'command' : 'forced');
  return [RES.ACCEPTED];
}

function px4ModeRejectText() { // PX4 prints this at most once a second
  const t = now();
  if (t - st.lastModeRejectText < PX4_MODE_REJECT_TEXT_S) return;
  st.lastModeRejectText = t;
  statustext(SEV.CRITICAL, 'Switching to Offboard is currently not available');
}

// --refuse-land / --refuse-land-mode: the ACK's result, or null when unanswered.
const refusalResult = kind => (kind === 'denied' ? RES.DENIED : kind === 'unsupported' ? RES.UNSUPPORTED : null);
const isLandModeAsked = (main, sub) => (PX4 ? Math.round(main) === PX4_AUTO && Math.round(sub || 0) === PX4_SUB_LAND
  : Math.round(main) === APM_LAND);

function modeRequest(baseMode, main, sub) {
  if (!(baseMode & 1)) return [RES.DENIED, 'not_custom_mode']; // only custom modes are understood
  if (cfg.refuseLandMode !== null && isLandModeAsked(main, sub)) return [refusalResult(cfg.refuseLandMode), 'refuse_land_mode'];
  if (PX4) {
    main = Math.round(main); sub = Math.round(sub || 0);
    if (!PX4_MAIN[main]) return [RES.DENIED, 'unknown_mode'];
    if (main !== PX4_AUTO) sub = 0;
    if (main === PX4_OFFBOARD) {
      if (st.pilotOverride) return [RES.TEMPORARILY_REJECTED, 'takeover'];
      if (!st.ready) { px4ModeRejectText(); return [RES.TEMPORARILY_REJECTED, 'not_ready']; }
      const t = now();
      const recent = st.setpointTimes.filter(x => t - x <= 1.0).length;
      if (recent <= 2) { px4ModeRejectText(); return [RES.TEMPORARILY_REJECTED, 'no_setpoints']; } // needs > 2 Hz over the last 1 s
    }
    setMode({ main, sub }, 'command');
    return [RES.ACCEPTED];
  }
  const m = Math.round(main);
  if (APM_MODES[m] === undefined) return [RES.DENIED, 'unknown_mode'];
  if (m === APM_GUIDED && st.pilotOverride) return [RES.TEMPORARILY_REJECTED, 'takeover'];
  if (APM_NEEDS_POSITION.has(m) && !st.ready) {
    statustext(SEV.WARNING, `Mode change to ${APM_MODES[m]} failed: requires position`);
    return [RES.FAILED, 'not_ready'];
  }
  setMode(m, 'command');
  return [RES.ACCEPTED];
}

function ack(command, result, from) {
  const a = new common.CommandAck();
  a.command = command; a.result = result; a.progress = 0; a.resultParam2 = 0;
  a.targetSystem = from ? from.sysid : 0; a.targetComponent = from ? from.compid : 0;
  tx(a);
  event('ack', { command, result });
}

// Runs a handler, acks (unless sendAck is false), logs a refusal, then sends the handler's texts.
function respond(command, handler, from, sendAck = true) {
  updateReadiness();
  deferredTexts = [];
  let res, reason;
  try { [res, reason] = handler(); } finally {
    const texts = deferredTexts;
    deferredTexts = null;
    if (res !== undefined) {
      if (sendAck && res !== null) ack(command, res, from); // null: unanswered (--refuse-land ... unanswered)
      if (res !== RES.ACCEPTED) event('refused', { command, result: res, reason: reason ?? 'refused' });
    }
    for (const [sev, text] of texts) statustext(sev, text);
  }
}

function commandHandler(c) {
  // c: {command, p: [p1..p7]}
  const [p1, p2, p3, , , , p7] = c.p;
  switch (c.command) {
    case CMD.DO_SET_MODE: return modeRequest(p1, p2, p3);
    case CMD.ARM_DISARM:
      if (p1 === 1) return armRequest(p2 === FORCE_MAGIC);
      if (p1 === 0) return disarmRequest(p2 === FORCE_MAGIC);
      return [RES.DENIED, 'bad_param1'];
    case CMD.SET_MESSAGE_INTERVAL: return streamRequest(p1, p2);
    case CMD.NAV_TAKEOFF:
      if (PX4) return [RES.UNSUPPORTED, 'unsupported']; // PX4 take-off here is by OFFBOARD vz setpoints
      if (st.armed && isGuided() && p7 > 0) {
        st.takeoffTarget = p7;
        st.cmd = { vx: 0, vy: 0, vz: 0, yawRate: 0 };
        event('takeoff', { phase: 'start', target_alt: r(p7) });
        return [RES.ACCEPTED];
      }
      return [RES.FAILED, 'not_armed_in_guided'];
    case CMD.NAV_LAND:
      if (cfg.refuseLand !== null) return [refusalResult(cfg.refuseLand), 'refuse_land'];
      setMode(PX4 ? { main: PX4_AUTO, sub: PX4_SUB_LAND } : APM_LAND, 'command');
      return [RES.ACCEPTED];
    default: return [RES.UNSUPPORTED, 'unsupported'];
  }
}

const Z_HOLD_GAIN = 2.0; // 1/s: the fake's altitude hold for z position setpoints
const addressedToUs = ts => ts === 0 || ts === cfg.sysid;

function handleSetpoint(m) {
  if (!addressedToUs(m.targetSystem)) return;
  const frame = m.coordinateFrame;
  const body = frame === 8 || frame === 9 || frame === 12;
  if (frame !== 1 && !body) return; // unsupported frame: not a setpoint for us
  const t = now();
  st.setpoints++;
  st.lastSetpoint = t;
  st.apmSetpointStale = false;
  st.setpointTimes.push(t);
  while (st.setpointTimes.length && t - st.setpointTimes[0] > 1.0) st.setpointTimes.shift();
  if (st.pilotOverride) return; // pilot has the sticks
  const mask = m.typeMask;
  const use = (bit, v) => ((mask & bit) ? 0 : (Number.isFinite(v) ? v : 0));
  let vx = use(8, m.vx), vy = use(16, m.vy);
  const vz = use(32, m.vz), yr = use(2048, m.yawRate);
  if (body) { // forward/right -> north/east by the current yaw (yaw only)
    const c = Math.cos(st.yaw), s = Math.sin(st.yaw);
    [vx, vy] = [vx * c - vy * s, vx * s + vy * c];
  }
  const h = Math.hypot(vx, vy);
  if (h > MAX_H) { vx *= MAX_H / h; vy *= MAX_H / h; }
  st.cmd = {
    vx, vy,
    vz: Math.max(-MAX_V, Math.min(MAX_V, vz)),
    yawRate: Math.max(-MAX_YAW_RATE, Math.min(MAX_YAW_RATE, yr)),
    // Like PX4, each axis on its own: a z position (frame 1, bit 4 clear) is held by the fake's own loop.
    zTarget: frame === 1 && !(mask & 4) && Number.isFinite(m.z) ? m.z : null,
  };
}

function handlePacket(packet) {
  if (!(packet.protocol instanceof MavLinkProtocolV2)) return; // MAVLink v2 only
  const clazz = REGISTRY[packet.header.msgid];
  if (!clazz) return;
  let m;
  try { m = packet.protocol.data(packet.payload, clazz); } catch (_) { return; }
  const from = { sysid: packet.header.sysid, compid: packet.header.compid };
  switch (packet.header.msgid) {
    case common.CommandLong.MSG_ID:
    case common.CommandInt.MSG_ID: {
      if (!addressedToUs(m.targetSystem)) return;
      const c = { command: m.command, p: [m._param1, m._param2, m._param3, m._param4, m._param5, m._param6, m._param7] };
      respond(c.command, () => commandHandler(c), from);
      break;
    }
    case common.SetMode.MSG_ID: {
      if (!addressedToUs(m.targetSystem)) return;
      // ArduPilot acks SET_MODE with COMMAND_ACK(command=11); PX4 (here) does not ack it
      respond(common.SetMode.MSG_ID, () => (PX4 ? modeRequest(m.baseMode, (m.customMode >>> 16) & 0xff, (m.customMode >>> 24) & 0xff)
        : modeRequest(m.baseMode, m.customMode, 0)), from, !PX4);
      break;
    }
    case common.SetPositionTargetLocalNed.MSG_ID: handleSetpoint(m); break;
    default: break; // heartbeats and everything else: ignored
  }
}

// ---------------------------------------------------------------- simulation
let lastTick = now();
function tick() {
  const t = now();
  const dt = Math.min(0.25, Math.max(0, t - lastTick));
  lastTick = t;

  updateReadiness();

  // mode logic driven by time
  if (isOffboard() && t - st.lastSetpoint > cfg.offboardLoss) {
    const since = r(t - st.lastSetpoint);
    event('offboard_lost', { since_last_setpoint_s: since });
    setMode({ main: PX4_POSCTL, sub: 0 }, 'offboard_lost');
  }
  if (isGuided() && !st.apmSetpointStale && t - st.lastSetpoint > APM_SETPOINT_TIMEOUT) {
    st.apmSetpointStale = true;
    st.cmd = { vx: 0, vy: 0, vz: 0, yawRate: 0 };
  }
  if (cfg.takeoverAfter !== null && !st.pilotOverride) {
    if (PX4 && isOffboard() && t - st.offboardSince >= cfg.takeoverAfter) {
      const from = modeName();
      st.pilotOverride = true;
      setMode({ main: PX4_POSCTL, sub: 0 }, 'takeover');
      event('takeover', { from, to: modeName() });
    }
    if (!PX4) {
      if (isGuided() && alt() > 0.5) { if (st.guidedHighSince === null) st.guidedHighSince = t; } else st.guidedHighSince = null;
      if (st.guidedHighSince !== null && t - st.guidedHighSince >= cfg.takeoverAfter) {
        const from = modeName();
        st.pilotOverride = true;
        setMode(APM_LOITER, 'takeover');
        event('takeover', { from, to: modeName() });
      }
    }
  }
  if (cfg.silentAfter !== null && !st.silent && st.firstArmedAt !== null && t - st.firstArmedAt >= cfg.silentAfter) {
    st.silent = true;
    event('silent', { after_armed_s: cfg.silentAfter });
  }
  if (cfg.stopStreamsAfter !== null && !st.streamsStopped && st.firstArmedAt !== null
      && t - st.firstArmedAt >= cfg.stopStreamsAfter) {
    st.streamsStopped = true;
    const msgids = [...streams.keys()].sort((a, b) => a - b);
    for (const id of msgids) stopStream(id);
    event('streams_stopped', { after_armed_s: cfg.stopStreamsAfter, msgids });
  }

  // desired velocity (NED)
  let v = { vx: 0, vy: 0, vz: 0, yawRate: 0 };
  if (st.armed) {
    if (isLand()) v.vz = LAND_SPEED;
    else if (PX4 && isOffboard()) v = { ...st.cmd };
    else if (!PX4 && isGuided()) {
      if (st.takeoffTarget !== null) v.vz = -APM_TAKEOFF_SPEED;
      else if (st.airborne) v = { ...st.cmd };
    }
  } else if (alt() > 0) v.vz = MAX_V; // disarmed in the air: drops
  if (v.zTarget !== undefined && v.zTarget !== null) {
    v.vz = Math.max(-MAX_V, Math.min(MAX_V, Z_HOLD_GAIN * (v.zTarget - st.z)));
  }
  const onGround = alt() <= 1e-6;
  if (onGround && !(st.armed && v.vz < 0)) v = { vx: 0, vy: 0, vz: 0, yawRate: 0 };

  st.vx = v.vx; st.vy = v.vy; st.vz = v.vz; st.yawRate = v.yawRate;
  st.x += st.vx * dt; st.y += st.vy * dt; st.z += st.vz * dt;
  st.yaw += st.yawRate * dt;
  st.yaw = Math.atan2(Math.sin(st.yaw), Math.cos(st.yaw)); // keep in (-pi, pi]
  if (st.z > 0) { st.z = 0; if (st.vz > 0) st.vz = 0; }

  if (!PX4 && st.takeoffTarget !== null && alt() >= st.takeoffTarget) {
    st.z = -st.takeoffTarget;
    st.vz = 0;
    event('takeoff', { phase: 'done', alt: r(alt()) });
    st.takeoffTarget = null;
    st.airborne = true;
    st.lastSetpoint = t; // the 3 s setpoint timeout counts from reaching the altitude
    st.apmSetpointStale = false;
  }
  if (!PX4 && st.airborne && alt() <= 1e-6 && st.takeoffTarget === null) st.airborne = false;
  if (isLand() && st.armed && alt() <= 1e-6) { st.vz = 0; setArmed(false, 'landed'); }
}

function logState() {
  writeLine({
    t: r(now()), kind: 'state', mode: modeName(), armed: st.armed,
    x: r(st.x), y: r(st.y), z: r(st.z), alt: r(alt()), yaw: r(st.yaw, 4),
    vx: r(st.vx), vy: r(st.vy), vz: r(st.vz), yaw_rate: r(st.yawRate, 4),
    setpoints: st.setpoints, silent: st.silent,
    ...(cfg.signingKey ? { bad_signatures: badSig.count } : {}),
  });
}

// ---------------------------------------------------------------- wiring
// UDP: one splitter per datagram: a UDP datagram holds whole frames, so a bogus or cut frame must not
// swallow bytes of the next datagram (node-mavlink's splitter is a byte-stream splitter).
// TCP: one splitter per connection, so a frame split across reads is put back together.
// With --signing-key each frame is checked here, before it is parsed; in --listen mode only a sender
// of a validly signed frame becomes the peer.
const parser = new MavLinkPacketParser();
function onFrame(chunk, rinfo) {
  if (cfg.signingKey) {
    if (!verifyFrame(chunk.buffer)) { badSig.count++; logBadSignatures(); return; }
    if (cfg.listen !== null) adoptPeer(rinfo);
  }
  st.heard = true;
  parser.write(chunk);
}
function splitDatagram(buf, rinfo) {
  const splitter = new MavLinkPacketSplitter();
  splitter.on('data', chunk => onFrame(chunk, rinfo));
  splitter.end(buf);
}
parser.on('data', p => {
  try { handlePacket(p); } catch (e) { process.stderr.write(`fake_autopilot: dropped a packet: ${e && e.message}\n`); }
});

function adoptPeer(rinfo) {
  const fresh = !peer || peer.address !== rinfo.address || peer.port !== rinfo.port;
  peer = { address: rinfo.address, port: rinfo.port };
  if (fresh) sendHeartbeat(); // let a new client see us without waiting a full second
}

function onTcpConnection(s) {
  const replaced = tcpClient !== null;
  if (replaced) {
    const old = tcpClient;
    tcpClient = null;
    old.destroy();
    event('client_gone', { transport: 'tcp', reason: 'replaced' });
  }
  tcpClient = s;
  s.setNoDelay(true);
  event('client', { transport: 'tcp', address: s.remoteAddress, port: s.remotePort, replaced });
  const splitter = new MavLinkPacketSplitter();
  splitter.on('data', chunk => { if (tcpClient === s) onFrame(chunk, null); });
  s.on('data', d => { if (tcpClient === s) splitter.write(d); });
  s.on('error', () => { /* reset by the client: 'close' follows */ });
  s.on('close', () => {
    if (tcpClient !== s) return;
    tcpClient = null;
    event('client_gone', { transport: 'tcp', reason: 'closed' });
  });
  if (st.vehicleT0 === null) startVehicle('tcp_client'); // sends the first heartbeat
  else sendHeartbeat(); // let a new client see us without waiting a full second
}

const timers = [];
function startLogging() {
  timers.push(setInterval(() => { if (cfg.signingKey) logBadSignatures(); logState(); }, 100));
  logState();
}

// The vehicle's clock (readiness, physics, heartbeat): at bind for UDP, at the first client for TCP.
function startVehicle(trigger) {
  st.vehicleT0 = now();
  lastTick = now();
  event('started', { trigger, ready_after_s: cfg.readyAfter });
  updateReadiness();
  timers.push(setInterval(tick, 1000 / PHYSICS_HZ));
  timers.push(setInterval(() => { if (linkUp()) sendHeartbeat(); }, 1000));
  if (linkUp()) sendHeartbeat();
}

let server = null;
function shutdown() {
  for (const t of timers) clearInterval(t);
  for (const id of [...streams.keys()]) stopStream(id);
  logState();
  try { if (sock) sock.close(); } catch (_) { /* already closed */ }
  if (tcpClient) tcpClient.destroy();
  if (server) server.close();
  if (logFd !== null) { try { fs.closeSync(logFd); } catch (_) { /* ignore */ } }
  process.exit(0);
}
process.on('SIGTERM', shutdown);
process.on('SIGINT', shutdown);

function fatalSocket(e) {
  process.stderr.write(`fake_autopilot: socket error: ${e.message}\n`);
  process.exit(1);
}

if (cfg.tcpListen !== null) {
  server = net.createServer(onTcpConnection);
  server.on('error', fatalSocket);
  server.listen(cfg.tcpListen, '127.0.0.1', startLogging);
} else {
  sock.on('message', (buf, rinfo) => {
    if (cfg.listen !== null && !cfg.signingKey) adoptPeer(rinfo);
    splitDatagram(buf, rinfo);
  });
  sock.on('error', fatalSocket);
  const startUdp = () => { startLogging(); startVehicle('bind'); };
  if (cfg.connect) {
    dns.lookup(cfg.connect.host, { family: 4 }, (err, address) => {
      if (err) {
        process.stderr.write(`fake_autopilot: cannot resolve '${cfg.connect.host}': ${err.message}\n`);
        process.exit(2);
      }
      peer = { address, port: cfg.connect.port };
      sock.bind(0, '127.0.0.1', startUdp);
    });
  } else {
    sock.bind(cfg.listen, '127.0.0.1', startUdp);
  }
}
