"""FMU shell of the signal generator (fmus.models.signal_source)."""
from fmus.models.signal_source import SHAPES, SignalSource as SignalSourceModel
from fmus.shell import FmuShell


class SignalSource(FmuShell):
    """y(t) = offset + amplitude * f(t - start_time) for f in constant, step, ramp, sine, square.

    After a step ending at t the output is y(t), so a step placed at t0 shows at the communication point t0.
    """

    description = "Signal generator: constant, step, ramp, sine or square wave"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("shape", "step", "constant | step | ramp | sine | square", allowed=SHAPES)
        self.add_parameter("amplitude", 1.0, "amplitude")
        self.add_parameter("offset", 0.0, "value before start_time")
        self.add_parameter("start_time", 0.0, "time the signal starts [s]", unit="s")
        self.add_parameter("frequency", 1.0, "frequency of sine and square [Hz]", unit="Hz", min=0.0)
        self.add_parameter("phase", 0.0, "phase of the sine [rad]", unit="rad")
        self.add_output("y", "signal value", depends_on=[])
        self.model = None

    def initialize(self):
        self.model = SignalSourceModel(self.shape, self.amplitude, self.offset, self.start_time,
                                       self.frequency, self.phase)
        self.y = self.model.value(0.0)

    def step(self, current_time, step_size):
        self.y = self.model.value(current_time + step_size)
