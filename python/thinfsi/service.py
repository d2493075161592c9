"""A base for structure solvers that speak the coupling protocol (docs/protocol.md).

A solver implements StructureModel (the numerics: no socket, no message) and calls `main`:

    class MyRod(StructureModel):
        ...
    if __name__ == "__main__":
        sys.exit(main(lambda args: MyRod(...), add_arguments=..., default_name="my-rod"))

StructureService is the protocol's state machine for a structure (section 4: AWAIT_HELLO ->
READY --SetPressures--> LOADED --Advance--> READY): it turns the bytes of one request into one
reply and never raises; every malformed or untimely request gets the protocol's Error (section 6)
and the service goes on serving. Like the C++ services it serves one session and keeps its files
in the run folder (thinfsi.guard, docs/security.md). `serve` binds the REP socket and loops
(section 1). Needs Debian's python3-zmq and python3-protobuf.
"""
import argparse
import contextlib
import copy
import errno
import json
import math
import os
import signal
import sys
import time
import warnings

from . import __version__, protocol
from .guard import Refused, SessionGuard, read_text, write_replacing
from .guard import confined as confined_path


class StructureModel:
    """The interface a structure solver implements. Points and vectors are (x, y) pairs, in SI
    units; the protocol's conventions (docs/protocol.md section 2) apply: the quadrature normals
    are the rod's positive normals, p_plus acts on the side they point to."""

    capabilities = ("output", "checkpoint", "restore")
    time = 0.0  # the model's clock, s
    step = 0  # steps taken

    def node_count(self):
        """Number of interface points (the polyline's vertices)."""
        raise NotImplementedError

    def thickness(self):
        """h_s, m."""
        raise NotImplementedError

    def points(self):
        """The centreline's node positions."""
        raise NotImplementedError

    def velocities(self):
        """The nodes' velocities, one pair per node."""
        raise NotImplementedError

    def quadrature(self):
        """(points, unit positive normals, weights): where the structure wants its load."""
        raise NotImplementedError

    def dt_limit(self):
        """The largest stable step, s (math.inf for none)."""
        return math.inf

    def set_load(self, p_plus, p_minus):
        """The pressures of the next step, one pair per quadrature point (Pa)."""
        raise NotImplementedError

    def advance(self, dt):
        """One step of dt under the last load; updates time and step."""
        raise NotImplementedError

    def energies(self):
        """(kinetic, strain, work done by the load since the start), J per unit span."""
        return 0.0, 0.0, 0.0

    def write_output(self, prefix):
        """Writes the output files, named prefix + the solver's suffix (e.g. .structure.csv)."""

    def state(self):
        """The whole state as JSON-compatible values (for checkpoints)."""
        raise NotImplementedError

    def restore(self, state):
        """Sets the state from `state()`'s value; raises ValueError (naming what is wrong) and
        leaves the model unchanged for one that does not fit."""
        raise NotImplementedError


# The capability of ADVANCE save_state and REPEAT_STEP (docs/protocol.md section 5).
REPEAT_STEP = "repeat_step"


def flat(pairs):
    return [float(c) for p in pairs for c in p]


def enum_name(enum, value, prefix):
    """The name of an enum value without its prefix, also for values the schema does not define
    (proto3 keeps them: a peer may send any number)."""
    try:
        return enum.Name(value)[len(prefix):]
    except ValueError:
        return f"{value} (not a value of {enum.DESCRIPTOR.name})"


class StructureService:
    """The protocol state machine of a structure service around a StructureModel."""

    def __init__(self, pb, model, name, advance_delay=0.0, run_folder="", log=None):
        """`run_folder`: the folder OUTPUT, CHECKPOINT and RESTORE paths must lie in (empty: the
        owner's Hello.run_folder; neither: paths are not confined); `log`: where refusals are
        logged (a text stream, or None)."""
        self.pb, self.model, self.name, self.delay = pb, model, name, advance_delay
        self.guard = SessionGuard(run_folder, log)
        self.greeted = False
        self.loaded = False  # a SetPressures since the last Advance or Restore
        self.finished = False  # a Shutdown was answered
        self.quadrature_points = None  # of the latest InterfaceReply
        self.saved = None  # the model's state() kept by an ADVANCE with save_state

    def origin(self):
        return f"structure '{self.name}'"

    def error(self, code, message, request=None, expected=0, received=0, versions=(0, 0)):
        pb = self.pb
        env = pb.Envelope(protocol_version=pb.PROTOCOL_VERSION_CURRENT)
        if request is not None:
            env.sequence = request.sequence
        e = env.error
        e.code, e.message, e.origin = code, message, self.origin()
        e.expected, e.received = expected, received
        e.expected_version, e.received_version = versions
        return env

    def violation(self, request, expected, accepted):
        kind = request.WhichOneof("body")
        received = self.pb.Envelope.DESCRIPTOR.fields_by_name[kind].number
        name = self.kind_name(kind)
        return self.error(self.pb.ERROR_PROTOCOL_VIOLATION,
                          f"{self.origin()} cannot take {name} now; it accepts {accepted}",
                          request, expected, received)

    # ---------------------------------------------------------------------------- the request
    def handle(self, frames):
        """The reply Envelope to the request `frames` (a list of bytes); never raises."""
        pb = self.pb
        request = None
        try:
            if len(frames) != 1:
                return self.error(pb.ERROR_MALFORMED,
                                  f"a request must be one frame; this one had {len(frames)}")
            request = pb.Envelope()
            try:
                with warnings.catch_warnings():
                    # a stray end-group tag only warns ("not all data was converted")
                    warnings.simplefilter("error", RuntimeWarning)
                    request.ParseFromString(frames[0])
            except Exception:  # DecodeError, that warning, ...
                return self.error(pb.ERROR_MALFORMED, f"{len(frames[0])} bytes that do not parse "
                                  "as a thinfsi.wire.Envelope")
            return self.checked(request)
        except Exception as e:  # a fault in this service: reported, and the service goes on
            return self.error(pb.ERROR_MODEL_FAILURE, f"{self.origin()} failed on this request: "
                              f"{type(e).__name__}: {e}", request)

    def checked(self, request):
        pb = self.pb
        kind = request.WhichOneof("body")
        if kind is None:
            return self.error(pb.ERROR_MALFORMED, "the envelope carries no message body", request)
        if request.protocol_version != pb.PROTOCOL_VERSION_CURRENT:
            client = f"'{request.hello.client_name}'" if kind == "hello" else "the coordinator"
            return self.error(pb.ERROR_VERSION_MISMATCH,
                              f"{client} speaks protocol version {request.protocol_version} but "
                              f"{self.origin()} speaks version {pb.PROTOCOL_VERSION_CURRENT}; use "
                              "matching builds", request,
                              versions=(pb.PROTOCOL_VERSION_CURRENT, request.protocol_version))
        start = time.monotonic()
        try:
            if kind == "hello":
                reply = self.hello(request)
            elif not self.greeted:
                return self.violation(request, pb.KIND_HELLO, "HELLO first")
            else:
                self.guard.check_owner(request, self.kind_name(kind), self.origin())
                try:
                    reply = self.dispatch(request, kind)
                except (OSError, ValueError, ArithmeticError) as e:  # the model's or the file's
                    return self.error(pb.ERROR_MODEL_FAILURE, f"{self.origin()}: {e}", request)
        except Refused as e:
            return self.error(pb.ErrorCode.Value(e.code), str(e), request)
        if reply.WhichOneof("body") != "error":
            reply.service_seconds = time.monotonic() - start
        reply.protocol_version = pb.PROTOCOL_VERSION_CURRENT
        reply.sequence = request.sequence
        return reply

    def hello(self, request):
        pb, h = self.pb, request.hello
        if h.expected_role not in (pb.ROLE_UNSPECIFIED, pb.ROLE_STRUCTURE):
            wanted = enum_name(pb.Role, h.expected_role, "ROLE_")
            wanted = wanted.lower() if h.expected_role in pb.Role.values() else wanted
            return self.error(pb.ERROR_ROLE_MISMATCH,
                              f"'{h.client_name}' expects a {wanted} service but {self.origin()} "
                              "is a structure; check the endpoints", request)
        token = self.guard.greet(request, self.origin())
        self.greeted = True
        reply = pb.Envelope()
        r = reply.hello_reply
        r.session = token
        r.role, r.solver_name, r.solver_version = pb.ROLE_STRUCTURE, self.name, __version__
        r.capabilities.extend(list(self.model.capabilities) + ["python"])
        if self.repeats_steps():
            r.capabilities.append(REPEAT_STEP)
        r.structure.nodes = self.model.node_count()
        r.structure.thickness = self.model.thickness()
        return reply

    def dispatch(self, request, kind):
        pb, m = self.pb, self.model
        reply = pb.Envelope()
        if kind == "get_interface":
            self.fill_interface(reply.interface_reply)
        elif kind == "set_pressures":
            bad = self.check_pressures(request.set_pressures, request)
            if bad is not None:
                return bad
            m.set_load(list(request.set_pressures.p_plus), list(request.set_pressures.p_minus))
            self.loaded = True
            reply.ack.SetInParent()
        elif kind == "advance":
            if not self.loaded:
                return self.violation(request, pb.KIND_SET_PRESSURES, "SET_PRESSURES first")
            dt = request.advance.dt
            if not (dt > 0.0 and math.isfinite(dt)):
                return self.error(pb.ERROR_INVALID_ARGUMENT,
                                  f"ADVANCE needs a finite dt > 0; got {dt!r}", request)
            if request.advance.save_state:
                if not self.repeats_steps():
                    return self.error(pb.ERROR_NOT_SUPPORTED,
                                      f"{self.origin()} cannot keep its state for a repeated "
                                      f"step (ADVANCE save_state): its model has no state(); "
                                      "use the explicit coupling scheme with it", request)
                self.saved = copy.deepcopy(m.state())
            if self.delay > 0.0:
                time.sleep(self.delay)
            m.advance(dt)
            self.fill_advanced(reply.advanced)
            self.loaded = False
        elif kind == "output":
            self.check_path(request.output.path, kind)
            with self.confined(request.output.path, kind, make=True) as path:
                m.write_output(path)
            reply.ack.SetInParent()
        elif kind == "checkpoint":
            path = request.checkpoint.path
            self.check_path(path, kind)
            with self.confined(path, kind, make=True) as reached:
                write_replacing(reached, json.dumps(m.state()))
            reply.ack.SetInParent()
        elif kind == "restore":
            path = request.restore.path
            self.check_path(path, kind)
            with self.confined(path, kind) as reached:
                try:
                    text = read_text(reached)
                except OSError as e:
                    if e.errno != errno.ELOOP:
                        raise
                    self.guard.refuse("ERROR_PATH_REFUSED", self.origin(),
                                      f"RESTORE path '{path}': the file is a symbolic link; a "
                                      "service reads only real files of its run folder")
            try:
                state = json.loads(text)
            except ValueError as e:
                raise ValueError(f"the checkpoint {path} is not JSON ({e})") from None
            m.restore(state)
            self.fill_advanced(reply.advanced)
            self.loaded = False
            self.saved = None
        elif kind == "repeat_step":
            if self.saved is None:
                return self.error(pb.ERROR_PROTOCOL_VIOLATION,
                                  f"{self.origin()} has no state to repeat a step from: send "
                                  "ADVANCE with save_state first (a RESTORE forgets the kept "
                                  "state)", request)
            m.restore(copy.deepcopy(self.saved))
            self.fill_advanced(reply.advanced)
            self.loaded = False
        elif kind == "shutdown":
            self.finished = True
            reply.ack.SetInParent()
        else:
            expected = pb.KIND_ADVANCE if self.loaded else pb.KIND_SET_PRESSURES
            return self.violation(request, expected, "GET_INTERFACE, SET_PRESSURES, ADVANCE "
                                  "(after SET_PRESSURES), OUTPUT, CHECKPOINT, RESTORE, "
                                  "REPEAT_STEP, SHUTDOWN")
        return reply

    def kind_name(self, kind):
        """The request kind's name (GET_INTERFACE, ...) from its envelope field's name."""
        number = self.pb.Envelope.DESCRIPTOR.fields_by_name[kind].number
        return enum_name(self.pb.MessageKind, number, "KIND_")

    def check_path(self, path, kind):
        """Raises Refused (ERROR_PATH_REFUSED) for a path outside the run folder."""
        self.guard.check_path(path, self.kind_name(kind), self.origin())

    @contextlib.contextmanager
    def confined(self, path, kind, make=False):
        """A checked path reached through the run folder's descriptors (guard.confined); a
        refusal is logged as the guard logs its own."""
        try:
            with confined_path(self.guard.run_folder, path, self.kind_name(kind), make) as reached:
                yield reached
        except Refused as e:
            self.guard.refuse(e.code, self.origin(), str(e))

    def repeats_steps(self):
        """Whether the model can go back to a kept state (it implements state() and restore()):
        the "repeat_step" capability of implicit coupling."""
        cls = type(self.model)
        return cls.state is not StructureModel.state and cls.restore is not StructureModel.restore

    def check_pressures(self, p, request):
        """An INVALID_ARGUMENT reply for a load that does not fit the latest quadrature, or None."""
        pb = self.pb
        if self.quadrature_points is None:
            return self.error(pb.ERROR_INVALID_ARGUMENT, "SET_PRESSURES before any interface: "
                              "send GET_INTERFACE first", request)
        if len(p.p_plus) != self.quadrature_points or len(p.p_minus) != len(p.p_plus):
            return self.error(pb.ERROR_INVALID_ARGUMENT,
                              f"SET_PRESSURES carries {len(p.p_plus)}/{len(p.p_minus)} values "
                              f"(p_plus/p_minus); the structure has {self.quadrature_points} "
                              "quadrature points, one pair each", request)
        for side, values in (("p_plus", p.p_plus), ("p_minus", p.p_minus)):
            k = next((k for k, v in enumerate(values) if not math.isfinite(v)), None)
            if k is not None:
                return self.error(pb.ERROR_INVALID_ARGUMENT,
                                  f"SET_PRESSURES: {side}[{k}] = {values[k]!r} is not a finite "
                                  "pressure", request)
        return None

    def fill_interface(self, out):
        m = self.model
        q, normals, weights = m.quadrature()
        out.geometry.points.extend(flat(m.points()))
        out.geometry.velocities.extend(flat(m.velocities()))
        out.geometry.thickness = m.thickness()
        out.quadrature.points.extend(flat(q))
        out.quadrature.normals.extend(flat(normals))
        out.quadrature.weights.extend([float(w) for w in weights])
        limit = m.dt_limit()
        out.dt_limit = 0.0 if math.isinf(limit) else limit
        self.quadrature_points = len(q)

    def fill_advanced(self, out):
        m = self.model
        out.time, out.step = m.time, m.step
        self.fill_interface(out.interface)
        e = out.energies
        e.kinetic, e.strain, e.external_work = m.energies()


# --------------------------------------------------------------------------------- the process
LOOPBACK = ("tcp://127.", "tcp://localhost:", "tcp://[::1]:", "ipc://", "inproc://")


def add_service_arguments(parser, default_name):
    """The options every service takes (docs/protocol.md section 1)."""
    parser.add_argument("--endpoint", default="tcp://127.0.0.1:*",
                        help="the REP socket's address (default tcp://127.0.0.1:*: a free port)")
    parser.add_argument("--endpoint-file", default="",
                        help="write the bound endpoint there once listening")
    parser.add_argument("--allow-remote", action="store_true",
                        help="allow an endpoint that is not a loopback address")
    parser.add_argument("--idle-timeout", type=float, default=0.0,
                        help="exit after this many seconds without a request (0: never)")
    parser.add_argument("--parent-pid", type=int, default=0,
                        help="the process that started this one (a launcher): once it is gone, "
                             "exit after 10 s without a request")
    parser.add_argument("--run-dir", default="",
                        help="the run folder: OUTPUT, CHECKPOINT and RESTORE paths must lie in "
                             "it (default: the folder the coordinator's HELLO names)")
    parser.add_argument("--name", default=default_name, help="the solver's name in replies")
    parser.add_argument("--advance-delay", type=float, default=0.0,
                        help="seconds to wait in every ADVANCE (tests)")
    parser.add_argument("--proto-dir", default="",
                        help="where the generated bindings are (<build>/python), see "
                             "thinfsi.protocol")


SHUTDOWN_LINGER_MS = 1000  # how long the SHUTDOWN reply may take to go out at the exit
PARENT_GONE_GRACE = 10.0  # seconds without a request, once the parent is gone
# The shortest wait for the first request when an idle timeout is set: the launcher starts the
# services before the coordinator, which may take longer to start than a run's idle deadline.
FIRST_REQUEST_GRACE = 30.0


def serve(service, endpoint, endpoint_file="", idle_timeout=0.0, log=sys.stderr, parent_pid=0):
    """Binds a REP socket on `endpoint` and answers requests until SHUTDOWN, SIGINT/SIGTERM,
    `idle_timeout` seconds without one, or (parent_pid > 0) PARENT_GONE_GRACE seconds without one
    once that process is gone. Returns the reason it stopped; the reason of the last two begins
    with "error:"."""
    import zmq

    stop = []
    signal.signal(signal.SIGINT, lambda *_: stop.append(True))
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    context = zmq.Context()
    socket = context.socket(zmq.REP)
    socket.setsockopt(zmq.LINGER, 0)
    try:
        socket.bind(endpoint)
    except zmq.ZMQError as e:
        socket.close(0)
        context.term()
        raise OSError(f"cannot bind {endpoint}: {e}") from None
    bound = socket.getsockopt_string(zmq.LAST_ENDPOINT)
    if endpoint_file:
        write_replacing(endpoint_file, bound + "\n")  # never half a file, never through a link
    print(f"{service.name}: listening on {bound}", file=log, flush=True)
    last = time.monotonic()
    reason = "stopped by a signal"
    parent_gone = False
    idle = max(idle_timeout, FIRST_REQUEST_GRACE)  # until the first request
    while not stop:
        if socket.poll(100) == 0:
            if idle_timeout > 0 and time.monotonic() - last > idle:
                reason = (f"error: no request for {idle_timeout:g} s (--idle-timeout): the "
                          "coordinator is stopped, hung or gone; exiting")
                break
            parent_gone = parent_gone or (parent_pid > 0 and os.getppid() != parent_pid)
            if parent_gone and time.monotonic() - last > PARENT_GONE_GRACE:
                reason = (f"error: the process that started this service (pid {parent_pid}, "
                          f"--parent-pid) is gone and no request came for {PARENT_GONE_GRACE:g} s; "
                          "exiting")
                break
            continue
        frames = socket.recv_multipart()
        socket.send(service.handle(frames).SerializeToString())
        last = time.monotonic()
        idle = idle_timeout
        if service.finished:
            reason = "shut down by the coordinator"
            break
    print(f"{service.name}: {reason}", file=log, flush=True)
    # The SHUTDOWN reply may not be on the wire yet: let it go out (for at most a second; a
    # coordinator that is gone does not hold the exit longer). Otherwise drop what is queued.
    socket.close(SHUTDOWN_LINGER_MS if service.finished else 0)
    context.term()
    return reason


def main(make_model, description, default_name, add_arguments=None, argv=None, prog=None):
    """A service's whole main: parses the common options (and the model's, from
    `add_arguments(parser)`), builds the model with `make_model(args)` (a ValueError there is a
    bad option: exit status 2), and serves. Returns the exit status."""
    prog = prog or os.path.basename(sys.argv[0])
    ap = argparse.ArgumentParser(prog=prog, description=description)
    add_service_arguments(ap, default_name)
    if add_arguments:
        add_arguments(ap)
    args = ap.parse_args(argv)
    if not args.allow_remote and not args.endpoint.startswith(LOOPBACK):
        ap.error(f"--endpoint {args.endpoint} is not a loopback address; use tcp://127.0.0.1:PORT "
                 "or tcp://127.0.0.1:* (or --allow-remote)")
    try:
        pb = protocol.load(extra=[args.proto_dir])
    except ImportError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    try:
        model = make_model(args)
    except ValueError as e:
        ap.error(str(e))
    service = StructureService(pb, model, args.name, args.advance_delay, args.run_dir,
                               log=sys.stderr)
    try:
        reason = serve(service, args.endpoint, args.endpoint_file, args.idle_timeout,
                       parent_pid=args.parent_pid)
    except OSError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    return 3 if reason.startswith("error:") else 0
