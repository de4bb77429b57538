<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="WingRockActuator" instantiationToken="{6f1c2a4e-9b3d-4e57-8a23-e916ee71b834}" description="Roll-control actuator: first-order lag with rate and position limits, u&apos; = clamp((sat(u_cmd) - u)/tau, -rate_max, rate_max)" author="the wingrock-fmu developers" version="0.1.0" copyright="Copyright (c) the wingrock-fmu developers" license="MIT OR Apache-2.0" generationTool="wingrock-fmu fmi-layer 0.1.0" generationDateAndTime="2026-12-14T00:00:00Z" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="WingRockActuator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="WingRockActuator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit s="-3" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages returned with status fmi3Warning"/>
    <Category name="logStatusError" description="Messages returned with status fmi3Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages returned with status fmi3Fatal (always logged)"/>
    <Category name="logAll" description="All messages, including call traces"/>
    <Category name="logEvents" description="State-machine transitions and step results"/>
    <Category name="logStatusDiscard" description="Messages returned with status fmi3Discard"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" tolerance="1e-9" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="5" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u" valueReference="0" description="Applied roll acceleration, the plant&apos;s input u (the actuator&apos;s continuous state)" causality="output" variability="continuous" unit="rad/s2"/>
    <Float64 name="u_cmd" valueReference="10" description="Commanded roll acceleration (the controller&apos;s u), held over the step" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="der(u)" valueReference="1" description="Rate of the applied u: clamp((sat(u_cmd) - u)/tau, -rate_max, rate_max), sat clipping to +-u_max" causality="local" variability="continuous" unit="rad/s3" derivative="0"/>
    <Float64 name="tau" valueReference="20" description="Time constant of the first-order lag from the clipped command to the applied u" causality="parameter" variability="tunable" unit="s" min="5e-324" start="0.02"/>
    <Float64 name="rate_max" valueReference="21" description="Rate limit on |du/dt| of the applied roll acceleration" causality="parameter" variability="tunable" unit="rad/s3" min="5e-324" start="80"/>
    <Float64 name="u_max" valueReference="22" description="Position limit: the command is clipped to [-u_max, u_max] before the lag" causality="parameter" variability="tunable" unit="rad/s2" min="5e-324" start="20"/>
    <Float64 name="u0" valueReference="23" description="Initial applied roll acceleration; must lie in [-u_max, u_max]" causality="parameter" variability="fixed" unit="rad/s2" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies="0 23"/>
    <ContinuousStateDerivative valueReference="1" dependencies="0 10 20 21 22 23"/>
    <InitialUnknown valueReference="0" dependencies="23"/>
    <InitialUnknown valueReference="1" dependencies="10 20 21 22 23"/>
  </ModelStructure>
</fmiModelDescription>
