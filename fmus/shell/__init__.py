"""Base class of every component FMU: the thin pythonfmu layer over the model math.

The package holds one concern per module, imported one way (slave -> access, description, state ->
declarations): ``declarations`` (units, bounds, errors, value helpers), ``access`` (fmi2Get*/fmi2Set* plans and
parameters in Step Mode), ``description`` (the model description), ``state`` (the serialized FMU state),
``slave`` (:class:`FmuShell` itself: variables, FMI modes, checks, logging, state capture).

The component scripts in ``fmus/components`` subclass :class:`FmuShell`; the build step bundles this module
(and the model modules a component imports) into the FMU under a package name unique to that FMU, because
pythonfmu FMUs share one interpreter and its module table.

What the shell adds over ``pythonfmu.Fmi2Slave``:

* every variable gets an explicit variability and initial attribute, and ``to_xml`` writes the
  ``ModelStructure`` that pythonfmu leaves out (output dependencies and ``InitialUnknowns``), so the FMU
  validates clean and an importer can tell direct feedthrough from state outputs;
* vector and matrix variables use FMI structured names ``u[1]``, ``A[2,3]`` (1-based), backed by numpy arrays;
* units and bounds (see "Units, bounds and allowed strings" below), checked again inside the FMU, and a
  ``DefaultExperiment`` (start 0, ``default_stop_time``, ``default_step``: the step of the shipped scenarios);
* outputs are valid in Initialization Mode: a read between ``fmi2EnterInitializationMode`` and
  ``fmi2ExitInitializationMode`` runs ``initialize()`` on the current parameters and inputs (again after any
  set), so a host that reads outputs there (libcosim does) gets the values it would read right after exit,
  bit for bit; ``initialize()`` therefore builds everything afresh from the parameters. Log messages of those
  trial runs are held back and only those of the run that stands are emitted, once;
* errors: a bad parameter (``ParameterError``, or a ``ValueError`` raised while building the model) is logged
  as one line ``QuadrotorPlant: parameter arm_length = 0: must be > 0``, a ``UsageError`` in ``do_step`` (a
  step the FMU cannot take) likewise; any other exception is logged with its traceback. ``do_step`` returns
  ``False`` after logging (the importer gets ``fmi2Error``/``fmi2Discard``, the instance stays alive). A failed
  initialization and refused state bytes (below) raise: pythonfmu's binary turns every exception into
  ``fmi2Fatal``, its only way to fail ``fmi2ExitInitializationMode`` and ``fmi2DeSerializeFMUstate``. Those
  exceptions carry ``fmi2_status = 3`` (fmi2Error) and ``logged`` (True when the FMU has already logged the
  one-line message), for an FMI binary that returns that status instead and keeps the instance alive;
* ``fmi2Get*``/``fmi2Set*`` move a whole vector per call: each list of value references a host passes is
  compiled once into an access plan (a slice or index array of the numpy array behind ``u[1]``..``u[n]``,
  one ``attrgetter`` for scalar attributes, the variable's own getter/setter for anything else) and the plan
  is cached by the tuple of references (from a list's second call on, up to 256 lists per call type; other
  calls go element by element), so a call costs one numpy slice instead of a Python getter, setter and
  ``isinstance`` per value (pythonfmu's ``get_real``/``set_real``). Values and the order of effects are
  those of pythonfmu's loop (bit for bit; a repeated reference is set in order, the last value stays). A
  reference that names no variable, or one that cannot be set (a vector output element, a constant), is
  logged as one line and raised with ``fmi2_status`` = fmi2Error before anything is set (the instance stays
  usable); a variable of another type is pythonfmu's TypeError (fmi2Fatal). The
  components whose model math runs on floats (``list_ports = True``) keep their vector inputs and outputs as
  Python lists of floats instead, and a plan moves a list slice: no numpy<->float conversion on either side;
  for them our binary gets each Real reference list as one function written out for it (``_qcs_written_out``);
* parameters in Step Mode (after ``fmi2ExitInitializationMode``): a host may set a parameter declared
  ``tunable=True`` (variability ``tunable``) between two steps; the value is checked against its declared
  bounds and given to the component's :meth:`FmuShell.retune`, which makes the model use it from the next
  ``fmi2DoStep`` on (the outputs already computed for the current communication point stay as they are). A
  fixed parameter, a value out of bounds or one ``retune`` refuses is logged as one line naming the parameter
  and answered fmi2Error, nothing changed (the instance stays usable; pythonfmu's own binary, used only
  without gcc, makes every exception fmi2Fatal). Before and in Initialization Mode every parameter is set
  freely: ``initialize()`` builds the model from them;
* ``getFMUstate``/``setFMUstate`` also capture the hidden state named in ``hidden_state`` (integrators,
  delay buffers, random generators) by deep copy; ``fmi2SerializeFMUstate`` writes it in the format below,
  never with pickle, so deserializing bytes from elsewhere cannot run code.

Units, bounds and allowed strings
---------------------------------
``add_parameter``/``add_array_parameter`` (and the input/output helpers) take ``unit=`` (written as the ``unit``
attribute, with a ``UnitDefinitions`` entry and its SI base-unit exponents), ``min=``/``max=`` (the FMI 2.0
attributes of the ``Real``/``Integer`` element, inclusive; for an array, bounds of every element) and
``exclusive_min=True`` when the lower bound itself is not allowed (``arm_length > 0``: the XML says
``min="0"``, the FMU refuses 0). FMI 2.0 has no attribute for the allowed values of a String parameter; they
are declared in the vendor annotation of this tool (FMI allows one element inside a ``Tool``)::

    <VendorAnnotations>
      <Tool name="quadrotor-cosim">
        <ParameterChecks>
          <String variable="form" allowed="known_delay known_delay_control unknown_lambda unknown_delay"/>
          <ExclusiveMin variable="arm_length"/>
          <ExclusiveMin variable="J"/>
        </ParameterChecks>
      </Tool>
    </VendorAnnotations>

``String/@allowed`` is the space-separated list of every accepted value (the values contain no spaces);
``ExclusiveMin`` says that the variable's ``min`` itself is refused (``value > min``). ``variable`` is the
name of a scalar variable or the base name of an array parameter (``J`` for ``J[1]``..``J[3]``). Before
initializing, the FMU checks every declared bound and allowed string and fails with a ``ParameterError``
naming the variable (an importer can check the same before instantiating: ``min``/``max`` from the
ScalarVariable's type element, the rest from this annotation).

Serialized FMU state (format version 1)
---------------------------------------
``b"QCSSTATE"``, then little-endian uint16 format version, uint16 length + UTF-8 identity (model identifier and
GUID: the GUID derives from the source hash, so a state only loads into the same build of the same FMU),
uint64 length + UTF-8 JSON document, then a blob of raw array bytes. The JSON encodes the state dictionary:
JSON scalars as themselves, every other value as an object tagged ``"$"``: ``float`` (non-finite), ``list``,
``tuple``, ``dict`` (keys and values as lists), ``deque``, ``ndarray`` (dtype, shape, order, offset and size
in the blob, little-endian), ``npscalar``, ``generator`` (a numpy Generator: bit-generator name and state),
``object`` (a class of this FMU's own bundled package, by ``module:qualname``, and its attributes), ``enum``,
``function`` (a function of the bundled package, by name) and ``ref`` (a value met before, so shared
references stay shared, as with deepcopy). Decoding creates no class outside that package and calls no
constructor; anything else (wrong magic, version, identity, truncated or malformed document) is refused with
a ``StateFormatError`` naming the problem.
"""
from __future__ import annotations

from .access import _MAX_PLANS, _MAX_SEEN
from .declarations import (BUILD_INFO_FILE, TOOL_NAME, UNITS, ParameterError, StateFormatError, UsageError,
                           VariableAccessError)
from .slave import FmuShell
from .state import STATE_FORMAT_VERSION, STATE_MAGIC, decode_state, encode_state

__all__ = ["BUILD_INFO_FILE", "STATE_FORMAT_VERSION", "STATE_MAGIC", "TOOL_NAME", "UNITS", "FmuShell", "ParameterError",
           "StateFormatError", "UsageError", "VariableAccessError", "decode_state", "encode_state"]
