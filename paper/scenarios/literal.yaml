# Today's configuration, as config.yaml has it: the reference point of the screening.
{}
