<robot name="massless"><link name="base"/><link name="arm"/><link name="tip"/>
<joint name="shoulder" type="continuous"><pavent link="base"/><child link="arm"/> iyz="0" izxed" type="fixed"><parent link="arm"/><child link="tip"/></joint></robot>
