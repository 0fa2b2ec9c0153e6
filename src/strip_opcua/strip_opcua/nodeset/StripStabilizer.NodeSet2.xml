<?xml version='1.0' encoding='utf-8'?>
<UANodeSet xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xmlns:uax="http://opcfoundation.org/UA/2008/02/Types.xsd" xmlns:xsd="http://www.w3.org/2001/XMLSchema" xmlns="http://opcfoundation.org/UA/2011/03/UANodeSet.xsd">
  <NamespaceUris>
    <Uri>http://strip-stabilizer.invalid/UA/StripStabilizer/</Uri>
  </NamespaceUris>
  <Aliases>
    <Alias Alias="Boolean">i=1</Alias>
    <Alias Alias="UInt16">i=5</Alias>
    <Alias Alias="Int32">i=6</Alias>
    <Alias Alias="UInt32">i=7</Alias>
    <Alias Alias="Double">i=11</Alias>
    <Alias Alias="String">i=12</Alias>
    <Alias Alias="DateTime">i=13</Alias>
    <Alias Alias="Organizes">i=35</Alias>
    <Alias Alias="HasModellingRule">i=37</Alias>
    <Alias Alias="HasTypeDefinition">i=40</Alias>
    <Alias Alias="GeneratesEvent">i=41</Alias>
    <Alias Alias="HasProperty">i=46</Alias>
    <Alias Alias="HasComponent">i=47</Alias>
    <Alias Alias="Argument">i=296</Alias>
    <Alias Alias="Range">i=884</Alias>
    <Alias Alias="EUInformation">i=887</Alias>
  </Aliases>
  <UAObject NodeId="ns=1;s=StripStabilizer" BrowseName="1:StripStabilizer" ParentNodeId="i=85" EventNotifier="1">
    <DisplayName>StripStabilizer</DisplayName>
    <Description>StripStabilizer</Description>
    <References>
      <Reference ReferenceType="Organizes" IsForward="false">i=85</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Scheduler</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Commands</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.SetVibrationControl</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.SetFlatnessControl</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.AcknowledgeAlarms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.ResetFaults</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.StartRecording</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.StopRecording</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.SetStripData</Reference>
      <Reference ReferenceType="GeneratesEvent">i=2915</Reference>
    </References>
  </UAObject>
  <UAObject NodeId="ns=1;s=StripStabilizer.Line" BrowseName="1:Line" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>Line</DisplayName>
    <Description>Line</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.State</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.ControlMode</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.VibrationControl</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.FlatnessControl</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.LineTime</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.Tension</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.Width</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.Thickness</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.LineSpeed</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.Bow</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.VibrationRms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.ReferenceRms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.OutcomeDb</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.OutcomePercent</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Line.Heartbeat</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.State" BrowseName="1:State" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="String">
    <DisplayName>State</DisplayName>
    <Description>starting | running | fault</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.ControlMode" BrowseName="1:ControlMode" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="String">
    <DisplayName>ControlMode</DisplayName>
    <Description>vibration+flatness | vibration | flatness | off | unknown</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.VibrationControl" BrowseName="1:VibrationControl" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Boolean">
    <DisplayName>VibrationControl</DisplayName>
    <Description>VibrationControl</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.FlatnessControl" BrowseName="1:FlatnessControl" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Boolean">
    <DisplayName>FlatnessControl</DisplayName>
    <Description>FlatnessControl</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.LineTime" BrowseName="1:LineTime" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>LineTime</DisplayName>
    <Description>line (simulated) time of the newest sample</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.LineTime.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.LineTime.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.LineTime.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.LineTime" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.LineTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.LineTime.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.LineTime" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.LineTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Tension" BrowseName="1:Tension" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>Tension</DisplayName>
    <Description>strip tension</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Tension.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Tension.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Tension.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.Tension" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Tension</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Tension.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.Tension" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Tension</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Width" BrowseName="1:Width" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>Width</DisplayName>
    <Description>strip width</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Width.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Width.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Width.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.Width" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Width</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Width.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.Width" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Width</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Thickness" BrowseName="1:Thickness" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>Thickness</DisplayName>
    <Description>strip thickness</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Thickness.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Thickness.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Thickness.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.Thickness" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Thickness</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Thickness.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.Thickness" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Thickness</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.LineSpeed" BrowseName="1:LineSpeed" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>LineSpeed</DisplayName>
    <Description>line speed</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.LineSpeed.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.LineSpeed.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.LineSpeed.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.LineSpeed" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.LineSpeed</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.LineSpeed.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.LineSpeed" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.LineSpeed</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Bow" BrowseName="1:Bow" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>Bow</DisplayName>
    <Description>crossbow: largest deviation of the positions from the chord of the edges</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Bow.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.Bow.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Bow.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.Bow" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Bow</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Bow.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.Bow" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.Bow</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.VibrationRms" BrowseName="1:VibrationRms" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>VibrationRms</DisplayName>
    <Description>RMS over the channels of their vibration RMS</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.VibrationRms.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.VibrationRms.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.VibrationRms.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.VibrationRms" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.VibrationRms.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.VibrationRms" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.ReferenceRms" BrowseName="1:ReferenceRms" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>ReferenceRms</DisplayName>
    <Description>vibration RMS of the last control-off reference</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.ReferenceRms.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.ReferenceRms.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.ReferenceRms.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.ReferenceRms" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.ReferenceRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.ReferenceRms.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.ReferenceRms" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.ReferenceRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.OutcomeDb" BrowseName="1:OutcomeDb" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>OutcomeDb</DisplayName>
    <Description>20 log10(vibration now / control-off reference); negative = less vibration</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.OutcomeDb.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.OutcomeDb.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.OutcomeDb.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.OutcomeDb" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.OutcomeDb</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.OutcomeDb.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.OutcomeDb" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.OutcomeDb</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.OutcomePercent" BrowseName="1:OutcomePercent" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Double">
    <DisplayName>OutcomePercent</DisplayName>
    <Description>vibration removed against the control-off reference</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.OutcomePercent.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Line.OutcomePercent.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.OutcomePercent.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Line.OutcomePercent" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.OutcomePercent</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.OutcomePercent.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Line.OutcomePercent" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Line.OutcomePercent</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Line.Heartbeat" BrowseName="1:Heartbeat" ParentNodeId="ns=1;s=StripStabilizer.Line" DataType="UInt32">
    <DisplayName>Heartbeat</DisplayName>
    <Description>counts up at every refresh (10 Hz) while the server is serving</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Line</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Scheduler" BrowseName="1:Scheduler" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>Scheduler</DisplayName>
    <Description>Scheduler</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Scheduler.KPpf</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Scheduler.KCrit</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Scheduler.Margin</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.KPpf" BrowseName="1:KPpf" ParentNodeId="ns=1;s=StripStabilizer.Scheduler" DataType="Double">
    <DisplayName>KPpf</DisplayName>
    <Description>PPF gain applied</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Scheduler.KPpf.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Scheduler.KPpf.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.KPpf.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Scheduler.KPpf" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Scheduler.KPpf</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.KPpf.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Scheduler.KPpf" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Scheduler.KPpf</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.KCrit" BrowseName="1:KCrit" ParentNodeId="ns=1;s=StripStabilizer.Scheduler" DataType="Double">
    <DisplayName>KCrit</DisplayName>
    <Description>stability limit the margin applies to (K_crit_true)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Scheduler.KCrit.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Scheduler.KCrit.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.KCrit.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Scheduler.KCrit" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Scheduler.KCrit</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.KCrit.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Scheduler.KCrit" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Scheduler.KCrit</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.Margin" BrowseName="1:Margin" ParentNodeId="ns=1;s=StripStabilizer.Scheduler" DataType="Double">
    <DisplayName>Margin</DisplayName>
    <Description>K_PPF / K_crit_true target</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Scheduler.Margin.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Scheduler.Margin.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.Margin.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Scheduler.Margin" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Scheduler.Margin</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Scheduler.Margin.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Scheduler.Margin" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Scheduler.Margin</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms" BrowseName="1:Alarms" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>Alarms</DisplayName>
    <Description>Alarms</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.ActiveCount</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.UnacknowledgedCount</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel1</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel2</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel3</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel4</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel5</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Plant</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Scheduler</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Recorder</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.LineStatus</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Communication</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Other</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.ActiveCount" BrowseName="1:ActiveCount" ParentNodeId="ns=1;s=StripStabilizer.Alarms" DataType="UInt32">
    <DisplayName>ActiveCount</DisplayName>
    <Description>ActiveCount</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.UnacknowledgedCount" BrowseName="1:UnacknowledgedCount" ParentNodeId="ns=1;s=StripStabilizer.Alarms" DataType="UInt32">
    <DisplayName>UnacknowledgedCount</DisplayName>
    <Description>UnacknowledgedCount</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Commands" BrowseName="1:Commands" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>Commands</DisplayName>
    <Description>Commands</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Commands.LastCommand</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Commands.LastResult</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Commands.LastCommand" BrowseName="1:LastCommand" ParentNodeId="ns=1;s=StripStabilizer.Commands" DataType="String">
    <DisplayName>LastCommand</DisplayName>
    <Description>method, caller and time</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Commands</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Commands.LastResult" BrowseName="1:LastResult" ParentNodeId="ns=1;s=StripStabilizer.Commands" DataType="String">
    <DisplayName>LastResult</DisplayName>
    <Description>Good, or the Bad status code and the reason</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Commands</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels" BrowseName="1:Channels" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>Channels</DisplayName>
    <Description>Channels</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
    </References>
  </UAObject>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel1" BrowseName="1:Channel1" ParentNodeId="ns=1;s=StripStabilizer.Channels">
    <DisplayName>Channel1</DisplayName>
    <Description>Channel1</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.GapMean</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Position</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.ForceUse</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.State</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.ControlMode</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Trend</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.GapMean" BrowseName="1:GapMean" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="Double">
    <DisplayName>GapMean</DisplayName>
    <Description>mean gap to the +z magnet over the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.GapMean.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.GapMean.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.GapMean.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.GapMean" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.GapMean.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.GapMean" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Position" BrowseName="1:Position" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="Double">
    <DisplayName>Position</DisplayName>
    <Description>strip position: nominal gap - gap mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Position.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Position.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Position.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Position" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Position.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Position" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms" BrowseName="1:VibrationRms" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="Double">
    <DisplayName>VibrationRms</DisplayName>
    <Description>RMS of the gap about its window mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak" BrowseName="1:VibrationPeak" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="Double">
    <DisplayName>VibrationPeak</DisplayName>
    <Description>largest |gap - mean| in the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.ForceUse" BrowseName="1:ForceUse" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="Double">
    <DisplayName>ForceUse</DisplayName>
    <Description>largest |force| in the window in % of the force limit</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.ForceUse.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.ForceUse.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.ForceUse.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.ForceUse" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.ForceUse.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.ForceUse" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.State" BrowseName="1:State" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="String">
    <DisplayName>State</DisplayName>
    <Description>controlling | saturated | waiting | off | faulted | no data</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.ControlMode" BrowseName="1:ControlMode" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="String">
    <DisplayName>ControlMode</DisplayName>
    <Description>vibration+flatness | vibration | flatness | off | unknown: the operator's mode of this channel (SetVibrationControl, SetFlatnessControl)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107: 0 NORMAL, 1 FAILURE, 2 CHECK_FUNCTION, 3 OFF_SPEC, 4 MAINTENANCE_REQUIRED</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>the controller's status text (the reason of a fault)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend" BrowseName="1:Trend" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1">
    <DisplayName>Trend</DisplayName>
    <Description>Trend</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap" BrowseName="1:Gap" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Gap</DisplayName>
    <Description>the last 100 gap samples (NaN = missing or rejected)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force" BrowseName="1:Force" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Force</DisplayName>
    <Description>the forces sent with the last 100 samples</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime" BrowseName="1:StartTime" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend" DataType="Double">
    <DisplayName>StartTime</DisplayName>
    <Description>line time of the first sample of the block</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod" BrowseName="1:SamplePeriod" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend" DataType="Double">
    <DisplayName>SamplePeriod</DisplayName>
    <Description>constant time step between the samples (x axis)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel1.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel2" BrowseName="1:Channel2" ParentNodeId="ns=1;s=StripStabilizer.Channels">
    <DisplayName>Channel2</DisplayName>
    <Description>Channel2</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.GapMean</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Position</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.ForceUse</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.State</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.ControlMode</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Trend</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.GapMean" BrowseName="1:GapMean" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="Double">
    <DisplayName>GapMean</DisplayName>
    <Description>mean gap to the +z magnet over the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.GapMean.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.GapMean.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.GapMean.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.GapMean" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.GapMean.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.GapMean" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Position" BrowseName="1:Position" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="Double">
    <DisplayName>Position</DisplayName>
    <Description>strip position: nominal gap - gap mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Position.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Position.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Position.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Position" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Position.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Position" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms" BrowseName="1:VibrationRms" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="Double">
    <DisplayName>VibrationRms</DisplayName>
    <Description>RMS of the gap about its window mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak" BrowseName="1:VibrationPeak" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="Double">
    <DisplayName>VibrationPeak</DisplayName>
    <Description>largest |gap - mean| in the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.ForceUse" BrowseName="1:ForceUse" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="Double">
    <DisplayName>ForceUse</DisplayName>
    <Description>largest |force| in the window in % of the force limit</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.ForceUse.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.ForceUse.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.ForceUse.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.ForceUse" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.ForceUse.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.ForceUse" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.State" BrowseName="1:State" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="String">
    <DisplayName>State</DisplayName>
    <Description>controlling | saturated | waiting | off | faulted | no data</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.ControlMode" BrowseName="1:ControlMode" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="String">
    <DisplayName>ControlMode</DisplayName>
    <Description>vibration+flatness | vibration | flatness | off | unknown: the operator's mode of this channel (SetVibrationControl, SetFlatnessControl)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107: 0 NORMAL, 1 FAILURE, 2 CHECK_FUNCTION, 3 OFF_SPEC, 4 MAINTENANCE_REQUIRED</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>the controller's status text (the reason of a fault)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend" BrowseName="1:Trend" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2">
    <DisplayName>Trend</DisplayName>
    <Description>Trend</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap" BrowseName="1:Gap" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Gap</DisplayName>
    <Description>the last 100 gap samples (NaN = missing or rejected)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force" BrowseName="1:Force" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Force</DisplayName>
    <Description>the forces sent with the last 100 samples</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime" BrowseName="1:StartTime" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend" DataType="Double">
    <DisplayName>StartTime</DisplayName>
    <Description>line time of the first sample of the block</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod" BrowseName="1:SamplePeriod" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend" DataType="Double">
    <DisplayName>SamplePeriod</DisplayName>
    <Description>constant time step between the samples (x axis)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel2.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel3" BrowseName="1:Channel3" ParentNodeId="ns=1;s=StripStabilizer.Channels">
    <DisplayName>Channel3</DisplayName>
    <Description>Channel3</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.GapMean</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Position</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.ForceUse</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.State</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.ControlMode</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Trend</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.GapMean" BrowseName="1:GapMean" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="Double">
    <DisplayName>GapMean</DisplayName>
    <Description>mean gap to the +z magnet over the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.GapMean.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.GapMean.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.GapMean.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.GapMean" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.GapMean.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.GapMean" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Position" BrowseName="1:Position" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="Double">
    <DisplayName>Position</DisplayName>
    <Description>strip position: nominal gap - gap mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Position.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Position.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Position.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Position" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Position.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Position" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms" BrowseName="1:VibrationRms" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="Double">
    <DisplayName>VibrationRms</DisplayName>
    <Description>RMS of the gap about its window mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak" BrowseName="1:VibrationPeak" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="Double">
    <DisplayName>VibrationPeak</DisplayName>
    <Description>largest |gap - mean| in the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.ForceUse" BrowseName="1:ForceUse" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="Double">
    <DisplayName>ForceUse</DisplayName>
    <Description>largest |force| in the window in % of the force limit</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.ForceUse.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.ForceUse.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.ForceUse.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.ForceUse" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.ForceUse.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.ForceUse" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.State" BrowseName="1:State" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="String">
    <DisplayName>State</DisplayName>
    <Description>controlling | saturated | waiting | off | faulted | no data</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.ControlMode" BrowseName="1:ControlMode" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="String">
    <DisplayName>ControlMode</DisplayName>
    <Description>vibration+flatness | vibration | flatness | off | unknown: the operator's mode of this channel (SetVibrationControl, SetFlatnessControl)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107: 0 NORMAL, 1 FAILURE, 2 CHECK_FUNCTION, 3 OFF_SPEC, 4 MAINTENANCE_REQUIRED</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>the controller's status text (the reason of a fault)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend" BrowseName="1:Trend" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3">
    <DisplayName>Trend</DisplayName>
    <Description>Trend</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap" BrowseName="1:Gap" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Gap</DisplayName>
    <Description>the last 100 gap samples (NaN = missing or rejected)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force" BrowseName="1:Force" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Force</DisplayName>
    <Description>the forces sent with the last 100 samples</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime" BrowseName="1:StartTime" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend" DataType="Double">
    <DisplayName>StartTime</DisplayName>
    <Description>line time of the first sample of the block</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod" BrowseName="1:SamplePeriod" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend" DataType="Double">
    <DisplayName>SamplePeriod</DisplayName>
    <Description>constant time step between the samples (x axis)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel3.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel4" BrowseName="1:Channel4" ParentNodeId="ns=1;s=StripStabilizer.Channels">
    <DisplayName>Channel4</DisplayName>
    <Description>Channel4</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.GapMean</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Position</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.ForceUse</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.State</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.ControlMode</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Trend</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.GapMean" BrowseName="1:GapMean" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="Double">
    <DisplayName>GapMean</DisplayName>
    <Description>mean gap to the +z magnet over the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.GapMean.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.GapMean.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.GapMean.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.GapMean" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.GapMean.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.GapMean" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Position" BrowseName="1:Position" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="Double">
    <DisplayName>Position</DisplayName>
    <Description>strip position: nominal gap - gap mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Position.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Position.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Position.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Position" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Position.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Position" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms" BrowseName="1:VibrationRms" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="Double">
    <DisplayName>VibrationRms</DisplayName>
    <Description>RMS of the gap about its window mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak" BrowseName="1:VibrationPeak" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="Double">
    <DisplayName>VibrationPeak</DisplayName>
    <Description>largest |gap - mean| in the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.ForceUse" BrowseName="1:ForceUse" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="Double">
    <DisplayName>ForceUse</DisplayName>
    <Description>largest |force| in the window in % of the force limit</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.ForceUse.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.ForceUse.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.ForceUse.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.ForceUse" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.ForceUse.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.ForceUse" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.State" BrowseName="1:State" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="String">
    <DisplayName>State</DisplayName>
    <Description>controlling | saturated | waiting | off | faulted | no data</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.ControlMode" BrowseName="1:ControlMode" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="String">
    <DisplayName>ControlMode</DisplayName>
    <Description>vibration+flatness | vibration | flatness | off | unknown: the operator's mode of this channel (SetVibrationControl, SetFlatnessControl)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107: 0 NORMAL, 1 FAILURE, 2 CHECK_FUNCTION, 3 OFF_SPEC, 4 MAINTENANCE_REQUIRED</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>the controller's status text (the reason of a fault)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend" BrowseName="1:Trend" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4">
    <DisplayName>Trend</DisplayName>
    <Description>Trend</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap" BrowseName="1:Gap" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Gap</DisplayName>
    <Description>the last 100 gap samples (NaN = missing or rejected)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force" BrowseName="1:Force" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Force</DisplayName>
    <Description>the forces sent with the last 100 samples</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime" BrowseName="1:StartTime" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend" DataType="Double">
    <DisplayName>StartTime</DisplayName>
    <Description>line time of the first sample of the block</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod" BrowseName="1:SamplePeriod" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend" DataType="Double">
    <DisplayName>SamplePeriod</DisplayName>
    <Description>constant time step between the samples (x axis)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel4.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel5" BrowseName="1:Channel5" ParentNodeId="ns=1;s=StripStabilizer.Channels">
    <DisplayName>Channel5</DisplayName>
    <Description>Channel5</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.GapMean</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Position</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.ForceUse</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.State</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.ControlMode</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Trend</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.GapMean" BrowseName="1:GapMean" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="Double">
    <DisplayName>GapMean</DisplayName>
    <Description>mean gap to the +z magnet over the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.GapMean.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.GapMean.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.GapMean.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.GapMean" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.GapMean.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.GapMean" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.GapMean</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Position" BrowseName="1:Position" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="Double">
    <DisplayName>Position</DisplayName>
    <Description>strip position: nominal gap - gap mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Position.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Position.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Position.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Position" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Position.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Position" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Position</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms" BrowseName="1:VibrationRms" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="Double">
    <DisplayName>VibrationRms</DisplayName>
    <Description>RMS of the gap about its window mean</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.VibrationRms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak" BrowseName="1:VibrationPeak" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="Double">
    <DisplayName>VibrationPeak</DisplayName>
    <Description>largest |gap - mean| in the window</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.VibrationPeak</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.ForceUse" BrowseName="1:ForceUse" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="Double">
    <DisplayName>ForceUse</DisplayName>
    <Description>largest |force| in the window in % of the force limit</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.ForceUse.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.ForceUse.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.ForceUse.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.ForceUse" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.ForceUse.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.ForceUse" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.ForceUse</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.State" BrowseName="1:State" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="String">
    <DisplayName>State</DisplayName>
    <Description>controlling | saturated | waiting | off | faulted | no data</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.ControlMode" BrowseName="1:ControlMode" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="String">
    <DisplayName>ControlMode</DisplayName>
    <Description>vibration+flatness | vibration | flatness | off | unknown: the operator's mode of this channel (SetVibrationControl, SetFlatnessControl)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107: 0 NORMAL, 1 FAILURE, 2 CHECK_FUNCTION, 3 OFF_SPEC, 4 MAINTENANCE_REQUIRED</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>the controller's status text (the reason of a fault)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend" BrowseName="1:Trend" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5">
    <DisplayName>Trend</DisplayName>
    <Description>Trend</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap" BrowseName="1:Gap" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Gap</DisplayName>
    <Description>the last 100 gap samples (NaN = missing or rejected)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Gap</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force" BrowseName="1:Force" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend" ValueRank="1" ArrayDimensions="100" DataType="Double">
    <DisplayName>Force</DisplayName>
    <Description>the forces sent with the last 100 samples</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.Force</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime" BrowseName="1:StartTime" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend" DataType="Double">
    <DisplayName>StartTime</DisplayName>
    <Description>line time of the first sample of the block</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.StartTime</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod" BrowseName="1:SamplePeriod" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend" DataType="Double">
    <DisplayName>SamplePeriod</DisplayName>
    <Description>constant time step between the samples (x axis)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=17570</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod.EURange</Reference>
      <Reference ReferenceType="HasProperty">ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod.EngineeringUnits</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod.EURange" BrowseName="0:EURange" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod" DataType="Range">
    <DisplayName>EURange</DisplayName>
    <Description>EURange</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod.EngineeringUnits" BrowseName="0:EngineeringUnits" ParentNodeId="ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod" DataType="EUInformation">
    <DisplayName>EngineeringUnits</DisplayName>
    <Description>EngineeringUnits</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.Channels.Channel5.Trend.SamplePeriod</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Channel1" BrowseName="1:Channel1" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Channel1</DisplayName>
    <Description>Channel1</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel1.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel1.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel1.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel1.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel1.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel1.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel1" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel1.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel1" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel1.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel1" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel1.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel1" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel1.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel1" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel1</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Channel2" BrowseName="1:Channel2" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Channel2</DisplayName>
    <Description>Channel2</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel2.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel2.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel2.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel2.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel2.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel2.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel2" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel2.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel2" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel2.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel2" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel2.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel2" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel2.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel2" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel2</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Channel3" BrowseName="1:Channel3" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Channel3</DisplayName>
    <Description>Channel3</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel3.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel3.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel3.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel3.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel3.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel3.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel3" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel3.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel3" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel3.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel3" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel3.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel3" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel3.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel3" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel3</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Channel4" BrowseName="1:Channel4" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Channel4</DisplayName>
    <Description>Channel4</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel4.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel4.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel4.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel4.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel4.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel4.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel4" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel4.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel4" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel4.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel4" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel4.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel4" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel4.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel4" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel4</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Channel5" BrowseName="1:Channel5" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Channel5</DisplayName>
    <Description>Channel5</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel5.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel5.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel5.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel5.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Channel5.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel5.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel5" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel5.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel5" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel5.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel5" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel5.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel5" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Channel5.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Channel5" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Channel5</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Plant" BrowseName="1:Plant" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Plant</DisplayName>
    <Description>Plant</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Plant.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Plant.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Plant.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Plant.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Plant.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Plant.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Plant" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Plant.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Plant" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Plant.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Plant" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Plant.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Plant" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Plant.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Plant" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Scheduler" BrowseName="1:Scheduler" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Scheduler</DisplayName>
    <Description>Scheduler</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Scheduler.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Scheduler.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Scheduler.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Scheduler.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Scheduler.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Scheduler.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Scheduler" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Scheduler.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Scheduler" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Scheduler.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Scheduler" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Scheduler.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Scheduler" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Scheduler.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Scheduler" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Recorder" BrowseName="1:Recorder" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Recorder</DisplayName>
    <Description>Recorder</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Recorder.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Recorder.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Recorder.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Recorder.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Recorder.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Recorder.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Recorder" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Recorder.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Recorder" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Recorder.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Recorder" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Recorder.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Recorder" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Recorder.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Recorder" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.LineStatus" BrowseName="1:LineStatus" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>LineStatus</DisplayName>
    <Description>LineStatus</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.LineStatus.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.LineStatus.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.LineStatus.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.LineStatus.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.LineStatus.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.LineStatus.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.LineStatus" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.LineStatus.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.LineStatus" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.LineStatus.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.LineStatus" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.LineStatus.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.LineStatus" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.LineStatus.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.LineStatus" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Communication" BrowseName="1:Communication" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Communication</DisplayName>
    <Description>Communication</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Communication.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Communication.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Communication.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Communication.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Communication.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Communication.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Communication" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Communication</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Communication.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Communication" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Communication</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Communication.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Communication" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Communication</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Communication.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Communication" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Communication</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Communication.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Communication" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Communication</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Alarms.Other" BrowseName="1:Other" ParentNodeId="ns=1;s=StripStabilizer.Alarms">
    <DisplayName>Other</DisplayName>
    <Description>Other</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Other.Active</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Other.Acknowledged</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Other.Severity</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Other.Message</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Alarms.Other.Time</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Other.Active" BrowseName="1:Active" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Other" DataType="Boolean">
    <DisplayName>Active</DisplayName>
    <Description>Active</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Other</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Other.Acknowledged" BrowseName="1:Acknowledged" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Other" DataType="Boolean">
    <DisplayName>Acknowledged</DisplayName>
    <Description>Acknowledged</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Other</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Other.Severity" BrowseName="1:Severity" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Other" DataType="UInt16">
    <DisplayName>Severity</DisplayName>
    <Description>OPC UA severity 1-1000: 500 WARN, 700 STALE, 800 ERROR</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Other</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Other.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Other" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Other</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Alarms.Other.Time" BrowseName="1:Time" ParentNodeId="ns=1;s=StripStabilizer.Alarms.Other" DataType="DateTime">
    <DisplayName>Time</DisplayName>
    <Description>when it was raised</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Alarms.Other</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>Health</DisplayName>
    <Description>Health</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Plant</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Controllers</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Scheduler</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Recorder</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.LineStatus</Reference>
    </References>
  </UAObject>
  <UAObject NodeId="ns=1;s=StripStabilizer.Health.Plant" BrowseName="1:Plant" ParentNodeId="ns=1;s=StripStabilizer.Health">
    <DisplayName>Plant</DisplayName>
    <Description>Plant</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Plant.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Plant.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Plant.Message</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Plant.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Health.Plant" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Plant.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Health.Plant" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Plant.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Health.Plant" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Plant</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Health.Controllers" BrowseName="1:Controllers" ParentNodeId="ns=1;s=StripStabilizer.Health">
    <DisplayName>Controllers</DisplayName>
    <Description>Controllers</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Controllers.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Controllers.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Controllers.Message</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Controllers.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Health.Controllers" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Controllers</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Controllers.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Health.Controllers" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Controllers</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Controllers.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Health.Controllers" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Controllers</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Health.Scheduler" BrowseName="1:Scheduler" ParentNodeId="ns=1;s=StripStabilizer.Health">
    <DisplayName>Scheduler</DisplayName>
    <Description>Scheduler</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Scheduler.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Scheduler.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Scheduler.Message</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Scheduler.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Health.Scheduler" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Scheduler.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Health.Scheduler" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Scheduler.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Health.Scheduler" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Scheduler</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Health.Recorder" BrowseName="1:Recorder" ParentNodeId="ns=1;s=StripStabilizer.Health">
    <DisplayName>Recorder</DisplayName>
    <Description>Recorder</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Recorder.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Recorder.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.Recorder.Message</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Recorder.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Health.Recorder" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Recorder.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Health.Recorder" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.Recorder.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Health.Recorder" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.Recorder</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAObject NodeId="ns=1;s=StripStabilizer.Health.LineStatus" BrowseName="1:LineStatus" ParentNodeId="ns=1;s=StripStabilizer.Health">
    <DisplayName>LineStatus</DisplayName>
    <Description>LineStatus</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=58</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.LineStatus.Health</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.LineStatus.HealthName</Reference>
      <Reference ReferenceType="HasComponent">ns=1;s=StripStabilizer.Health.LineStatus.Message</Reference>
    </References>
  </UAObject>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.LineStatus.Health" BrowseName="1:Health" ParentNodeId="ns=1;s=StripStabilizer.Health.LineStatus" DataType="Int32">
    <DisplayName>Health</DisplayName>
    <Description>NAMUR NE 107</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.LineStatus.HealthName" BrowseName="1:HealthName" ParentNodeId="ns=1;s=StripStabilizer.Health.LineStatus" DataType="String">
    <DisplayName>HealthName</DisplayName>
    <Description>HealthName</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;s=StripStabilizer.Health.LineStatus.Message" BrowseName="1:Message" ParentNodeId="ns=1;s=StripStabilizer.Health.LineStatus" DataType="String">
    <DisplayName>Message</DisplayName>
    <Description>Message</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer.Health.LineStatus</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=63</Reference>
    </References>
  </UAVariable>
  <UAMethod NodeId="ns=1;s=StripStabilizer.SetVibrationControl" BrowseName="1:SetVibrationControl" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>SetVibrationControl</DisplayName>
    <Description>vibration (PPF) control on/off</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=1</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=2</Reference>
    </References>
  </UAMethod>
  <UAVariable NodeId="ns=1;i=1" BrowseName="0:InputArguments" ParentNodeId="ns=1;s=StripStabilizer.SetVibrationControl" ValueRank="0" DataType="Argument">
    <DisplayName>InputArguments</DisplayName>
    <Description>InputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.SetVibrationControl</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;i=2" BrowseName="0:OutputArguments" ParentNodeId="ns=1;s=StripStabilizer.SetVibrationControl" ValueRank="0" DataType="Argument">
    <DisplayName>OutputArguments</DisplayName>
    <Description>OutputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.SetVibrationControl</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAMethod NodeId="ns=1;s=StripStabilizer.SetFlatnessControl" BrowseName="1:SetFlatnessControl" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>SetFlatnessControl</DisplayName>
    <Description>flatness (integral) control on/off</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=3</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=4</Reference>
    </References>
  </UAMethod>
  <UAVariable NodeId="ns=1;i=3" BrowseName="0:InputArguments" ParentNodeId="ns=1;s=StripStabilizer.SetFlatnessControl" ValueRank="0" DataType="Argument">
    <DisplayName>InputArguments</DisplayName>
    <Description>InputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.SetFlatnessControl</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;i=4" BrowseName="0:OutputArguments" ParentNodeId="ns=1;s=StripStabilizer.SetFlatnessControl" ValueRank="0" DataType="Argument">
    <DisplayName>OutputArguments</DisplayName>
    <Description>OutputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.SetFlatnessControl</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAMethod NodeId="ns=1;s=StripStabilizer.AcknowledgeAlarms" BrowseName="1:AcknowledgeAlarms" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>AcknowledgeAlarms</DisplayName>
    <Description>acknowledge every unacknowledged alarm</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=5</Reference>
    </References>
  </UAMethod>
  <UAVariable NodeId="ns=1;i=5" BrowseName="0:OutputArguments" ParentNodeId="ns=1;s=StripStabilizer.AcknowledgeAlarms" ValueRank="0" DataType="Argument">
    <DisplayName>OutputArguments</DisplayName>
    <Description>OutputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.AcknowledgeAlarms</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAMethod NodeId="ns=1;s=StripStabilizer.ResetFaults" BrowseName="1:ResetFaults" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>ResetFaults</DisplayName>
    <Description>reset latched faults (contact, guard, timed-out channels)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=6</Reference>
    </References>
  </UAMethod>
  <UAVariable NodeId="ns=1;i=6" BrowseName="0:OutputArguments" ParentNodeId="ns=1;s=StripStabilizer.ResetFaults" ValueRank="0" DataType="Argument">
    <DisplayName>OutputArguments</DisplayName>
    <Description>OutputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.ResetFaults</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAMethod NodeId="ns=1;s=StripStabilizer.StartRecording" BrowseName="1:StartRecording" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>StartRecording</DisplayName>
    <Description>start a named recording of the whole line (a plain folder name; empty: named_&lt;date_time&gt;)</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=7</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=8</Reference>
    </References>
  </UAMethod>
  <UAVariable NodeId="ns=1;i=7" BrowseName="0:InputArguments" ParentNodeId="ns=1;s=StripStabilizer.StartRecording" ValueRank="0" DataType="Argument">
    <DisplayName>InputArguments</DisplayName>
    <Description>InputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.StartRecording</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;i=8" BrowseName="0:OutputArguments" ParentNodeId="ns=1;s=StripStabilizer.StartRecording" ValueRank="0" DataType="Argument">
    <DisplayName>OutputArguments</DisplayName>
    <Description>OutputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.StartRecording</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAMethod NodeId="ns=1;s=StripStabilizer.StopRecording" BrowseName="1:StopRecording" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>StopRecording</DisplayName>
    <Description>stop the open named recording</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=9</Reference>
    </References>
  </UAMethod>
  <UAVariable NodeId="ns=1;i=9" BrowseName="0:OutputArguments" ParentNodeId="ns=1;s=StripStabilizer.StopRecording" ValueRank="0" DataType="Argument">
    <DisplayName>OutputArguments</DisplayName>
    <Description>OutputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.StopRecording</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAMethod NodeId="ns=1;s=StripStabilizer.SetStripData" BrowseName="1:SetStripData" ParentNodeId="ns=1;s=StripStabilizer">
    <DisplayName>SetStripData</DisplayName>
    <Description>coil set-up data from the line PLC or Level 2 [m, m, N, m/s]</Description>
    <References>
      <Reference ReferenceType="HasComponent" IsForward="false">ns=1;s=StripStabilizer</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=10</Reference>
      <Reference ReferenceType="HasProperty">ns=1;i=11</Reference>
    </References>
  </UAMethod>
  <UAVariable NodeId="ns=1;i=10" BrowseName="0:InputArguments" ParentNodeId="ns=1;s=StripStabilizer.SetStripData" ValueRank="0" DataType="Argument">
    <DisplayName>InputArguments</DisplayName>
    <Description>InputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.SetStripData</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
  <UAVariable NodeId="ns=1;i=11" BrowseName="0:OutputArguments" ParentNodeId="ns=1;s=StripStabilizer.SetStripData" ValueRank="0" DataType="Argument">
    <DisplayName>OutputArguments</DisplayName>
    <Description>OutputArguments</Description>
    <References>
      <Reference ReferenceType="HasProperty" IsForward="false">ns=1;s=StripStabilizer.SetStripData</Reference>
      <Reference ReferenceType="HasTypeDefinition">i=68</Reference>
      <Reference ReferenceType="HasModellingRule">i=78</Reference>
    </References>
  </UAVariable>
</UANodeSet>
